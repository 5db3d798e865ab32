chapter: 9
title: Connections and what comes next
questions:
  - id: rlhf-paradigm
    type: single
    question: RLHF (used in LLM alignment) is most closely related to which imitation learning paradigm?
    choices:
      - text: "Behavioural cloning: the policy copies the outputs people preferred."
        correct: false
        feedback: "Supervised fine-tuning on demonstrations is the BC step that comes before RLHF. RLHF itself never copies an action; it learns a reward and optimises it, which lets the policy improve on every compared sample."
      - text: "DAgger: a human labels the states the learner visits with the right action."
        correct: false
        feedback: "Both query a person about the learner's own outputs, but DAgger asks for the correct action, and RLHF only for which of two outputs is better: a reward signal, not an action label."
      - text: "Inverse reinforcement learning: a reward model is fitted to what people prefer, and a policy is then optimised against that learned reward."
        correct: true
        feedback: "Yes. The data are comparisons (A is better than B) instead of demonstrations, but the structure is IRL's: learn a reward from human behaviour, then run RL on it. In the chapter, a Bradley–Terry model fitted to 1000 comparisons ranked held-out trajectories with a Spearman correlation of at least 0.96 on every seed, and planning on it was near-optimal."
      - text: "GAIL: a discriminator tells the learner's outputs from the expert's."
        correct: false
        feedback: "GAIL's reward is a classifier of expert against learner samples, retrained as the learner changes. RLHF's reward model is fitted to human comparisons and, in InstructGPT, held fixed while PPO optimises the policy."

  - id: bradley-terry
    type: numeric
    question: "Under the Bradley–Terry model with $\\beta = 1$, trajectory A has return 2.0 and trajectory B has return 1.0. With what probability does the labeller prefer A? (Three decimals.)"
    answer: 0.731
    tolerance: 0.001
    feedback_correct: "Right: $\\sigma(2 - 1) = 1/(1 + e^{-1}) \\approx 0.731$. Only the difference of the returns matters, so adding a constant to every reward changes no preference between trajectories of equal length."
    feedback_wrong: "$P(A \\succ B) = \\sigma(R_A - R_B) = 1 / (1 + e^{-(R_A - R_B)})$ with $R_A - R_B = 1$."

  - id: normalised-return
    type: numeric
    question: "In the chapter's gridworld the optimal policy returns $J^* = 11.62$ and the uniformly random policy $J_{random} = -3.02$. A policy planned on a learned reward returns $J = 10.90$. What is its normalised return $(J - J_{random}) / (J^* - J_{random})$? (Two decimals.)"
    answer: 0.95
    tolerance: 0.006
    feedback_correct: "Right: $13.92 / 14.64 \\approx 0.95$. In the chapter, weakly penalised reward models that ranked held-out trajectories with a Spearman correlation above 0.9 still planned policies that scored below 0.5 on this scale."
    feedback_wrong: "Subtract $J_{random}$ from both: $(10.90 + 3.02) / (11.62 + 3.02)$."

  - id: accuracy-not-return
    type: single
    question: "The depth-9 lookahead planner agreed with the expert's action on only about 80 % of held-out expert states, less than BC from 3 demonstrations (about 95 %), yet its true return was optimal and BC's was not. What explains it?"
    choices:
      - text: "All of the planner's disagreements lie in the rewarding corner, where two actions are equally good; BC's disagreements, fewer and mostly on the way there, cost return, and off the expert's path BC acts at random."
        correct: true
        feedback: "Yes. Accuracy counts every disagreement alike and only on the expert's states; return weighs each mistake by its consequences, on the states the policy itself reaches. Validate a policy by what it achieves."
      - text: "The planner has a worse model of the world than BC."
        correct: false
        feedback: "The planner searches the true model with the true reward; it is optimal. It just breaks the ties between equally good actions differently from the expert."
      - text: "The held-out set is too small to measure accuracy; with more test episodes the ranking would flip."
        correct: false
        feedback: "The gap is systematic: it appears on all five seeds with 100 test episodes each, and every one of the planner's disagreements is in the goal corner."

  - id: shallow-planner
    type: single
    question: "On chapter 5's world, a depth-4 lookahead planner on the true reward does little better than random, while on a reward recovered by MaxEnt IRL it often acts near-optimally. Why?"
    choices:
      - text: "A deeper search is always worse, so the depth-4 planner wins on any reward."
        correct: false
        feedback: "A deeper search never sees less: on the true reward, depth 9 is optimal and depth 4 is not."
      - text: "The nearest rewarding cell is 8 steps from the start: within 4 steps the true reward shows only step costs and a band to avoid, nothing to head for. The recovered reward rises along the way the expert went, so a short search already sees which way is up."
        correct: true
        feedback: "Yes: an online planner only sees reward it can reach. The recovered reward is dense where the expert was, which works like shaping; the chapter's true-reward planner needed depth 9 on every seed, the recovered ones a median of 3 or 4."
      - text: "MaxEnt IRL recovers the true reward exactly, with better numerical precision."
        correct: false
        feedback: "The recovered rewards look nothing like the true one (Figure 9.1); they differ from it by far more than rounding. What they share with it is the behaviour they make optimal."

  - id: over-optimisation
    type: multiple
    question: "A reward model ranks held-out trajectories well, but the policy optimised against it finds a state where the model's reward is wrong and goes there. Which measures address this? (Choose all that apply.)"
    choices:
      - text: "A KL penalty that keeps the optimised policy close to a reference policy, as in InstructGPT."
        correct: true
        feedback: "Yes: the policy is kept near where the reference policy already goes, where the reward model was trained."
      - text: "More comparisons, including of the trajectories the optimised policy produces."
        correct: true
        feedback: "Yes: the exploited states are ones the comparisons do not separate from the cells on the same paths, whose weights trade off against theirs; more comparisons, and ones that reach the exploited state, separate them. With 1000 pairs, even the weak penalty planned near-optimally on every seed."
      - text: "A stronger penalty on the reward model's weights, which keeps the weights of states the comparisons do not separate near zero."
        correct: true
        feedback: "Yes: in the chapter, raising the penalty from 0.001 to 0.03 removed every planned return below 0.5 from 100 pairs on."
      - text: "Checking that the rank correlation on held-out trajectories is high."
        correct: false
        feedback: "No: the exploited reward models had rank correlations above 0.9. Held-out trajectories come from the data distribution; the exploit lies off it."

  - id: play-data
    type: single
    question: "What does learning from play data (Lynch et al. 2019) change compared with per-task expert demonstrations?"
    choices:
      - text: "Play data remove the need for any robot data: the policy is trained on internet video."
        correct: false
        feedback: "Play is teleoperated robot data; it is only uncurated. Pre-training on web data is what foundation models such as π0 add, through their vision-language backbone."
      - text: "Play data come with rewards, so the policy can be trained by RL instead of imitation."
        correct: false
        feedback: "Play has no rewards and no task labels; the goal of each window is simply where it ended (hindsight relabelling)."
      - text: "An operator interacts freely, without a task; every window of the play is relabelled with the state it reached as its goal, and one goal-conditioned policy is trained for all tasks."
        correct: true
        feedback: "Yes. Play is cheap to collect and covers far more of the interaction space (about four times more than task demonstrations for the same collection time, by the paper's measure); one Play-LMP policy trained on it reached 85.5 % average success on 18 tasks, against 70.3 % for policies trained per task on expert demonstrations."
