chapter: 6
title: GAIL
questions:
  - id: policy-signal
    type: single
    question: In GAIL, what signal does the policy use to improve itself?
    choices:
      - text: "The cross-entropy between its actions and the expert's actions, as in behavioural cloning."
        correct: false
        feedback: "That is BC (chapter 1). GAIL's policy never sees a supervised target; it is scored by the discriminator on the states it reaches itself."
      - text: "The implicit reward $\\tilde r(s, a)$ read from the discriminator, which says how expert-like the learner's own pairs look; an RL step (PPO here) maximises it."
        correct: true
        feedback: "Yes. The environment's reward is never used for learning (the chapter records it only to evaluate), and the expert's actions reach the policy only through the discriminator."
      - text: "The environment's reward, as in ordinary reinforcement learning."
        correct: false
        feedback: "GAIL assumes no reward is given; the chapter's runs record the true return only to measure the result."
      - text: "The reward weights recovered by solving an MDP at every step, as in MaxEnt IRL."
        correct: false
        feedback: "GAIL skips that inner solve: the discriminator stands in for the reward and changes a little every round."

  - id: frozen-reward
    type: numeric
    question: "An untrained discriminator says $D = 1/2$ for every pair (with $D$ the probability of 'expert'). What reward per step does the form $-\\log(1 - D)$ pay? (Two decimals.)"
    answer: 0.693
    tolerance: 0.006
    feedback_correct: "Right: $-\\log(1/2) = \\log 2 \\approx 0.69$ per step, for every pair: on CartPole, where an episode ends when the pole falls, that alone pays for staying alive."
    feedback_wrong: "Substitute $D = 1/2$: $-\\log(1 - 1/2) = \\log 2$."

  - id: control
    type: single
    question: "With the reward $-\\log(1 - D)$ and no absorbing states, a CartPole learner whose discriminator is frozen (never trained) balanced the pole for a long time. Why?"
    choices:
      - text: "The frozen discriminator happens to prefer the expert's pairs."
        correct: false
        feedback: "Its last layer starts at zero, so it says exactly $D = 1/2$ for every pair: it prefers nothing."
      - text: "PPO uses the environment's reward when the discriminator is frozen."
        correct: false
        feedback: "The environment's reward is only recorded; the learner sees only the discriminator's reward."
      - text: "The reward is positive for every pair, and the episode ends when the pole falls, so a longer episode earns more: a survival bonus, not imitation."
        correct: true
        feedback: "Yes. That is why the chapter runs the control first: any result that the frozen control matches says nothing about imitation."

  - id: log-d
    type: single
    question: "On the same task, which way does the form $\\log D$ bias a learner when the discriminator cannot tell the pairs apart?"
    choices:
      - text: "Towards ending episodes early: every step costs $\\log D < 0$, so the shortest episode loses least."
        correct: true
        feedback: "Yes: the frozen control with $\\log D$ drops the pole faster than a random policy does. Tasks where finishing quickly is the goal would reward this bias instead."
      - text: "Towards surviving longer."
        correct: false
        feedback: "That is $-\\log(1 - D)$, which is always positive."
      - text: "It has no bias."
        correct: false
        feedback: "Its sign is fixed (always negative), and a fixed sign is a bias whenever the episode length depends on the agent."

  - id: logit
    type: single
    question: "The chapter's default reward is $\\log D - \\log(1 - D)$, with absorbing states. At the optimal discriminator $D^* = \\rho_E / (\\rho_E + \\rho_\\pi)$, what does this reward equal?"
    choices:
      - text: "Always $\\log 2$."
        correct: false
        feedback: "That is $-\\log(1 - D)$ at $D = 1/2$. The logit form is 0 at $D = 1/2$."
      - text: "$\\log \\rho_E(s, a) - \\log \\rho_\\pi(s, a)$: positive where the expert goes more often than the learner, negative where less, zero where they agree."
        correct: true
        feedback: "Yes. Its expectation under the learner is $-\\mathrm{KL}(\\bar\\rho_\\pi \\| \\bar\\rho_E) / (1 - \\gamma)$, with $\\bar\\rho = (1 - \\gamma)\\rho$ the normalised occupancies, so maximising it moves the learner's occupancy onto the expert's, with no built-in sign."
      - text: "The environment's reward, up to a constant."
        correct: false
        feedback: "It matches occupancies; it need not equal any particular reward."

  - id: convention
    type: single
    question: "A naive sketch of GAIL labels the expert's pairs 1 (so $D$ is the probability of 'expert') and rewards the policy with $-\\log D$. What does that policy learn?"
    choices:
      - text: "To imitate the expert, as intended."
        correct: false
        feedback: "Check the sign: with $D = P(\\text{expert})$, a pair that looks expert-like has $D \\approx 1$ and reward $-\\log D \\approx 0$, the lowest."
      - text: "Nothing: the reward is constant."
        correct: false
        feedback: "It varies with $D$; it just points the wrong way."
      - text: "To look unlike the expert: $-\\log D$ is largest where the discriminator is sure a pair is the learner's."
        correct: true
        feedback: "Yes. $-\\log D$ is the paper's reward for its convention, where $D$ is the probability of 'learner'. Fix one convention and derive the reward from it; the package's is stated once in its discriminator module."

  - id: why-gail
    type: multiple
    question: "From one subsampled CartPole trajectory (20 pairs), GAIL balanced the pole for about 191 of 200 steps on average where BC fell after about 25. What lets it? (Choose all that apply.)"
    choices:
      - text: "It uses the environment's reward."
        correct: false
        feedback: "It never does; the frozen control shows the chapter's set-up has no survival bonus to fall back on."
      - text: "It runs its own policy in the environment and is scored on the states it reaches itself, so it learns to recover from its own mistakes."
        correct: true
        feedback: "Yes: the remedy for distribution shift that DAgger buys with expert queries, GAIL buys with environment steps (81,920 of them here)."
      - text: "The discriminator scores the learner's own pairs, so the learner gets a training signal in states where no expert action was ever recorded."
        correct: true
        feedback: "Yes, though a weak one: the chapter's state distances show that, from one trajectory, some GAIL runs balance with their states farther from the expert's than a random policy's."
      - text: "It uses more expert data than BC."
        correct: false
        feedback: "Both get exactly the same 20 pairs."
