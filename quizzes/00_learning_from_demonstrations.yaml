chapter: 0
title: Learning from demonstrations
questions:
  - id: core-challenge
    type: single
    question: What is the core challenge that distinguishes imitation learning from standard supervised learning?
    choices:
      - text: There are too few actions to learn a good classifier.
        correct: false
        feedback: "The number of actions is not the issue; a discrete action space makes cloning a standard classification problem."
      - text: The learner's own actions decide which states it sees next, so at test time it meets states the expert's data never covered.
        correct: true
        feedback: "Right. The training pairs come from the expert's state distribution, the test states from the learner's; a small error moves the learner off the data, where it has nothing to go on, and errors compound."
      - text: Supervised learning cannot represent a stochastic policy.
        correct: false
        feedback: "A softmax classifier is a stochastic policy $\\pi(a \\mid s)$. The difficulty is where the data comes from, not what the model can represent."
      - text: Expert demonstrations are too noisy to fit with a classifier.
        correct: false
        feedback: "Noise hurts any supervised problem; it is not what makes imitation special. Even a policy that fits the data well drifts once it makes one mistake."
    explanation: "This mismatch between the expert's and the learner's state distributions is called distributional (or covariate) shift; chapters 1–3 measure it and fix it."

  - id: bonus
    type: single
    question: "In the dock world, the designer raises the dock bonus of the hand-written reward from 10 to 30 (everything else unchanged). What does the optimal policy of the new reward do?"
    choices:
      - text: It reaches the dock, but cuts straight through the mud.
        correct: true
        feedback: "Yes: with a bonus of 30 the dock is worth so much that the shortest route wins, and its true return drops to about −60 against the expert's −23."
      - text: It still parks on the path forever.
        correct: false
        feedback: "That is what it does with a bonus of 10 or 15. Look at the sweep table again: from a bonus of about 20 the dock becomes worth the trip."
      - text: It never moves from the start cell.
        correct: false
        feedback: "The start cell pays nothing under the hand-written reward, so staying there is never optimal."
      - text: It follows the path to the dock, exactly like the expert.
        correct: false
        feedback: "Only in a narrow window of bonuses (about 20–25) does it behave roughly like the expert; at 30 the mud shortcut is already optimal."
    explanation: "A reward written by hand has to be right in every detail at once; the demonstrations show the intended behaviour directly."

  - id: dataset
    type: multiple
    question: "Which of these does a demonstration dataset $\\mathcal D = \\{(s^{(i)}, a^{(i)})\\}$ give the learner? (Choose all that apply.)"
    choices:
      - text: The action the expert took in each of those states.
        correct: true
        feedback: "Yes: the $a^{(i)}$, the labels of behavioral cloning."
      - text: The states the expert visited.
        correct: true
        feedback: "Yes: the $s^{(i)}$."
      - text: What the expert would do in states it never visited.
        correct: false
        feedback: "No, and that is the whole problem. Only an interactive expert (DAgger, SMILe) can answer that."
      - text: The reward function the expert was optimising.
        correct: false
        feedback: "No: the reward is hidden. Inverse RL (chapters 4–5) tries to recover it from the pairs."

  - id: batch-only
    type: multiple
    question: "You have a fixed log of expert driving and no way to ask the expert anything new. Which methods can you still use? (Choose all that apply.)"
    choices:
      - text: Maximum-entropy inverse RL
        correct: true
        feedback: "Yes: IRL works from a batch of demonstrations (plus a model or simulator of the dynamics)."
      - text: Behavioral cloning
        correct: true
        feedback: "Yes: it needs only the batch of pairs."
      - text: DAgger
        correct: false
        feedback: "No: DAgger asks the expert to label the states the learner visits, which needs an interactive expert."
      - text: SMILe
        correct: false
        feedback: "No: like DAgger, SMILe queries the expert during training."

  - id: compounding
    type: numeric
    question: "A cloned policy makes a mistake independently with probability $\\delta = 0.01$ at each step. What is the probability that it makes no mistake at all in an episode of $H = 100$ steps? (Two decimals.)"
    answer: 0.366
    tolerance: 0.006
    feedback_correct: "Right: $(1 - 0.01)^{100} \\approx 0.37$. A 99 %-accurate classifier leaves the expert's path in most long episodes."
    feedback_wrong: "Each step is error-free with probability $0.99$, independently; multiply over the 100 steps."

  - id: expert-shift
    type: single
    question: "In the distribution-shift experiment, even the expert itself ($\\epsilon = 0$) enters a state the 10 demonstrations never visited with probability about 0.3 within 40 steps. Why?"
    choices:
      - text: The expert is not optimal.
        correct: false
        feedback: "The expert is optimal for the true reward (value iteration). Optimal behaviour still visits many states when the world is stochastic."
      - text: The forward pass that computes the probability is approximate.
        correct: false
        feedback: "The computation is exact: uncovered states are made absorbing and the state distribution is propagated through the model."
      - text: The dynamics are slippery, and 10 episodes do not reach every state the slips can lead to.
        correct: true
        feedback: "Yes: coverage is a property of the data as well as of the policy. More demonstrations shrink the gap (with 100 of them the expert's probability falls below 0.02), but a learner that errs widens it again."
