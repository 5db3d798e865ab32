chapter: 7
title: BC vs IRL
questions:
  - id: transfer
    type: single
    question: Which imitation learning approach is most likely to transfer well to a modified environment with different dynamics?
    choices:
      - text: "DAgger, because it trains on the states its own policy visits."
        correct: false
        feedback: "DAgger fixes covariate shift in the world it was trained in. Its policy is still a table of actions for the old world: at the new wall it says 'right', into it, and it docked within 60 steps with probability 0.06 to 0.07 on the five seeds. Its regret, about 8, is small only because discounting caps the cost of standing on pavement forever at 1/(1 − γ) = 20."
      - text: "Inverse RL: recover the reward, then plan (or run RL) again in the modified environment."
        correct: true
        feedback: "Yes, with its conditions: in the chapter the reward over cell types, re-planned, was optimal in the world with a wall and a new paved route and from a start in the mud on every seed, and within 4 units of optimal at slip 0.3. It needs the new world's model to plan in, and features that describe what stays the same."
      - text: "Behavioral cloning, trained on more demonstrations of the original environment."
        correct: false
        feedback: "More demonstrations cover more states of the original world, but a clone's actions encode the original world: at the new wall BC's table still says 'right', into it (regret 10 to 32 in the chapter)."
      - text: "All of them equally: the expert's actions are the same whatever the dynamics."
        correct: false
        feedback: "The expert's best actions change with the dynamics (with a wall, a new route is best). Only a learner that knows what the expert wanted can work out the new actions."

  - id: one-hot-transfer
    type: single
    question: "The chapter's IRL learner used two features (pavement, mud). With one weight per cell instead, its re-planned policy did worse than DAgger in the world with a paved bypass through the mud on all five seeds. Why?"
    choices:
      - text: "The bypass cells were mud when the expert avoided them, so their learned weights are low: nothing in one-hot features says a newly paved cell costs what the other paved cells cost."
        correct: true
        feedback: "Right. What a reward carries to a changed world is what its features say the states have in common; one-hot features say nothing is in common."
      - text: "One-hot MaxEnt IRL did not converge."
        correct: false
        feedback: "Even unconverged (residual 0.04 to 0.10, at its step cap), its plan lost under 5 units in the original world on 4 seeds of five (on the fifth, two neighbouring cells got rewards that sum above zero, and the plan shuttles between them instead of docking); the problem is what the weights mean in the new one."
      - text: "One-hot features make the reward non-linear, and value iteration cannot plan on it."
        correct: false
        feedback: "A reward with a weight per cell is still linear in the features, and value iteration plans on any reward."

  - id: scaling-labels
    type: numeric
    question: "In the stored sweep at horizon T = 60, BC with 120 expert labels has a mean cost of 88.5 and DAgger with the same 120 labels 71.8; the expert's cost is 42.3. What fraction of BC's excess cost over the expert does DAgger remove? (Two decimals.)"
    answer: 0.36
    tolerance: 0.01
    feedback_correct: "Right: (88.5 − 71.8) / (88.5 − 42.3) = 16.7 / 46.2 ≈ 0.36. DAgger spends its labels on the states its own policy visits, where BC's table has no entries."
    feedback_wrong: "The excess cost of a learner is its cost minus the expert's: compute the difference of the two excesses and divide by BC's."

  - id: irl-cost
    type: single
    question: "On the dock world, MaxEnt IRL with two cell-type features came within 1 % of the expert's mean cost from 120 labels, while BC needed 960 to be within 20 % on every seed. What does IRL pay instead?"
    choices:
      - text: "Nothing: IRL is better in every respect."
        correct: false
        feedback: "It needed the model and its features were chosen by hand; with one weight per cell it did worse than DAgger on the bypass on all five seeds."
      - text: "It needs the expert on call to label the states its policy visits."
        correct: false
        feedback: "That is DAgger's requirement. MaxEnt IRL learns from a fixed batch of demonstrations."
      - text: "It needs the world's transition model to plan in, and tens of thousands of times BC's compute per fit in the chapter's sweep, plus a new plan for every changed world."
        correct: true
        feedback: "Yes: IRL's high cost in the comparison table is compute and the model, not expert queries. Without a model, the recovered reward has to be optimised by RL in each changed environment, a training run per change."

  - id: horizon
    type: single
    question: "With only 30 expert labels, BC's expected cost in the dock world grows from 79 at T = 30 to 95 at T = 120. Why does it grow, and why so little?"
    choices:
      - text: "Longer horizons give the expert more time to correct the learner."
        correct: false
        feedback: "The expert does not act during BC's evaluation; BC runs alone."
      - text: "With few labels the robot can end up in states its table has no data for, wander before docking and pay at every step until it docks; once docked the episode ends, so the cost stops growing."
        correct: true
        feedback: "Right: every seed's 30 labels hold one whole demonstration, yet the clone is uniform in every state it never saw, so after a slip it wanders before it docks (within 60 steps with probability at least 0.98 on every seed). Cost that keeps growing with T is the signature of a policy that can get stuck; here the dock ends the episode. Chapter 2 measured the T² against T growth on a road without a terminal state, where it never stops."
      - text: "The horizon changes the demonstrations: with T = 120 the expert's episodes are longer and cover more mud."
        correct: false
        feedback: "The expert's route is 22 steps without a slip (about 26 on average): beyond T = 30, a longer horizon hardly changes its demonstrations."

  - id: identifiability
    type: multiple
    question: "MaxEnt IRL recovered (path, mud) weights of (−2.4, −21.9), (−23.3, −195.1), (−5.6, −47.4), (−11.6, −101.1) and (−0.9, −9.0) on five seeds; the truth is (−1, −20). Which statements are true?"
    choices:
      - text: "On seed 3 the demonstrations hold more mud than the least achievable, so some reward over the two types matches them."
        correct: false
        feedback: "No: the least mud count tests one reward direction only. For another, seed 3's demonstrations did better than any policy can in expectation (matching gap 0.065 > 0), so no reward matches them, and the residual stays at 0.076, above the gap."
      - text: "With enough iterations every seed would recover exactly (−1, −20)."
        correct: false
        feedback: "No: the reward is not identified by the behaviour. Even for the random seeds where the fit converges, the weights differ from the truth and from each other."
      - text: "On seed 1 the demonstrations contain less mud than any policy can achieve, so no reward matches them and the mud weight keeps falling."
        correct: true
        feedback: "Yes: its discounted mud count (0.30) is below the least achievable 0.317; the residual stays at 0.21."
      - text: "The scale of the weights is not identified: MaxEnt's soft-optimal expert becomes more deterministic as the weights grow, and the plans in the original world are the same."
        correct: true
        feedback: "Yes: every seed's reward re-plans the optimal route in the original world."
      - text: "The recovered mud-to-pavement ratio varies across seeds as much as the scale does."
        correct: false
        feedback: "No: the seeds whose demonstrations some reward matches (0, 2 and 4) recover a ratio of 8.4 to 9.9, rising only slightly with their mud counts (0.58 to 1.03): a factor of about 1.2, while the scale varies by a factor of about 6. On seeds 1 and 3 no reward matches, and the weights and their ratio are wherever the optimiser stops."
