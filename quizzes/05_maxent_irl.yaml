chapter: 5
title: MaxEnt IRL
questions:
  - id: principle
    type: single
    question: What does the maximum entropy principle guarantee about the distribution over trajectories it recovers?
    choices:
      - text: "The recovered reward equals the expert's true reward."
        correct: false
        feedback: "No method can promise that: rewards that differ by a constant (or that no feature can tell apart) produce the same behaviour."
      - text: "The expert's behaviour is exactly optimal under the recovered reward."
        correct: false
        feedback: "MaxEnt models a noisy expert whose better trajectories are exponentially more likely; in the room, the expert's regret under the MaxEnt rewards was 0.18 to 0.19."
      - text: "Among all distributions over trajectories that match the expert's feature expectations, it picks the one of maximum entropy: it commits to nothing the demonstrations do not show."
        correct: true
        feedback: "Yes. Feature matching is the constraint; maximum entropy is the least committal way to meet it, and its reward weights are the Lagrange multipliers."
      - text: "The learned policy is deterministic."
        correct: false
        feedback: "The opposite: it is a soft (Boltzmann) policy, which is how it reproduced the expert's 50/50 split."

  - id: gradient
    type: single
    question: "What is the gradient of the demonstrations' log-likelihood with respect to the reward weights $\\phi$?"
    choices:
      - text: "$\\mu_E - \\mathbb E_{\\pi_\\phi}[\\mu]$: the expert's feature counts minus those the current soft policy expects."
        correct: true
        feedback: "Yes: raise the weight of features the expert sees more often than the model does."
      - text: "$\\phi - \\mu_E$"
        correct: false
        feedback: "The gradient involves the model's expected counts, which need the soft backward and forward passes."
      - text: "The margin between the expert and the best competitor."
        correct: false
        feedback: "That is max-margin IRL's quantity (chapter 4)."

  - id: soft-backup
    type: single
    question: "In soft value iteration, what replaces the max over actions, and why does the code subtract each row's maximum first?"
    choices:
      - text: "A sum over actions; the maximum is subtracted to make it a probability."
        correct: false
        feedback: "The logarithm of the sum of exponentials is the soft maximum; the probabilities are $\\exp(Q - V)$."
      - text: "A log-sum-exp; subtracting the maximum keeps $\\exp$ from overflowing for large rewards without changing the result."
        correct: true
        feedback: "Yes: $\\log\\sum_a e^{Q_a} = m + \\log\\sum_a e^{Q_a - m}$ exactly."
      - text: "An average over actions; the maximum is subtracted to centre the values."
        correct: false
        feedback: "An average is the value of the uniform policy; the soft backup is a smooth maximum."

  - id: room-split
    type: numeric
    question: "In chapter 4's room, where the expert goes around the bar on either side equally often, with what probability does MaxEnt's policy go left? (Two decimals.)"
    answer: 0.5
    tolerance: 0.011
    feedback_correct: "Right: one reward, one stochastic policy, the expert's split, from every starting point the chapter tried."
    feedback_wrong: "Max-margin's rewards gave planners that took one side with probability 1 (or never left the start); MaxEnt's soft policy matches every feature count, including the split."

  - id: partition
    type: single
    question: "With a finite horizon, $\\gamma = 1$ and stochastic dynamics (the robot sometimes slips), what is the soft value $V_0(s)$ of the backward pass?"
    choices:
      - text: "The log-partition function $\\log \\sum_\\tau P_T(\\tau) \\exp R(\\tau)$ over the trajectories that start in $s$."
        correct: false
        feedback: "That holds for deterministic dynamics only. With slips, Jensen's inequality puts the soft value below it: the sum treats the slips as if the agent chose them."
      - text: "The optimal value of state $s$."
        correct: false
        feedback: "The soft value is larger: it adds the causal entropy of the soft policy to its expected reward."
      - text: "The maximum over policies of expected reward plus causal entropy, $\\max_\\pi \\mathbb E_\\pi[\\sum_t R(s_t, a_t) - \\log \\pi_t(a_t \\mid s_t)]$, which is at most $\\log \\sum_\\tau P_T(\\tau) \\exp R(\\tau)$ and below it once the slips lead to successors of different value."
        correct: true
        feedback: "Yes. The backup averages over the successors outside the exponential, so it never credits the agent with choosing its own slips. Only with deterministic dynamics is $V_0$ the log-partition function; the chapter enumerates every trajectory of a tiny MDP to show both."
      - text: "The probability of reaching $s$."
        correct: false
        feedback: "That comes from the forward pass (the state visitation frequencies)."

  - id: slow-tail
    type: single
    question: "In chapter 4's room the expert, once on the goal, never leaves it. Why does MaxEnt IRL's residual there fall only slowly (about like $1/k$ after $k$ steps)?"
    choices:
      - text: "No finite weights reproduce a behaviour that never happens: a soft policy always leaves the goal with some probability, so the goal's weight must grow without bound, and gradient ascent approaches that supremum only slowly."
        correct: true
        feedback: "Yes: the likelihood has no maximiser. Cells an expert never visits (weights to $-\\infty$) do the same; a deterministic expert is the zero-temperature limit of MaxEnt's model."
      - text: "Soft value iteration does not converge for some states."
        correct: false
        feedback: "It converges at the rate $\\gamma$ for every reward; the slowness is in the outer gradient loop."
      - text: "The learning rate is too small to matter."
        correct: false
        feedback: "No: a larger step (2.0) does not cure it. It dips below the tolerance sooner, then ends up swinging between the sides (P(left) 0.83 and 0.17 on alternate steps) instead of converging."
