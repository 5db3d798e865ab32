chapter: 1
title: Behavioral cloning
questions:
  - id: reliability
    type: single
    question: In behavioral cloning, what determines whether the policy is reliable in a given state?
    choices:
      - text: Whether the expert's demonstrations covered that state (or, for a network, states it can generalise from).
        correct: true
        feedback: "Yes. Where the expert went, the clone copies it; elsewhere a table is uniform and a network extrapolates, right or wrong."
      - text: How many actions the environment has.
        correct: false
        feedback: "The action count sets the size of the table, not where its entries are trustworthy."
      - text: How long the clone was trained.
        correct: false
        feedback: "Tabular cloning has no training time at all (it counts), and a network trained forever still knows nothing about states it never saw."
      - text: The reward the expert received in that state.
        correct: false
        feedback: "Behavioral cloning never sees a reward; it only sees (state, action) pairs."

  - id: mle-counts
    type: numeric
    question: "The expert visited state $s$ four times, taking action 0 three times and action 1 once; there are 3 actions. With one pseudo-count per action (Laplace smoothing), what is $\\pi(0 \\mid s)$? (Two decimals.)"
    answer: 0.571
    tolerance: 0.006
    feedback_correct: "Right: $(3 + 1)/(4 + 3) = 4/7 \\approx 0.57$."
    feedback_wrong: "Add one to every count, $N(s, \\cdot) = (3, 1, 0) + 1$, then divide by the row total."

  - id: cross-entropy
    type: single
    question: "Maximising the likelihood $\\prod_i \\pi_\\theta(a^{(i)} \\mid s^{(i)})$ of the expert's actions is the same as..."
    choices:
      - text: "minimising the cross-entropy loss $-\\frac1m \\sum_i \\log \\pi_\\theta(a^{(i)} \\mid s^{(i)})$"
        correct: true
        feedback: "Yes: the logarithm turns the product into a sum and flips the sign; the maximiser is unchanged."
      - text: "minimising the squared error between $\\pi_\\theta$ and the expert's reward"
        correct: false
        feedback: "There is no reward in behavioral cloning."
      - text: "maximising the entropy of $\\pi_\\theta$"
        correct: false
        feedback: "Maximum entropy would push the policy towards uniform, away from the expert."
      - text: "running value iteration on the demonstrations"
        correct: false
        feedback: "Value iteration needs a reward and a model; cloning is supervised learning."

  - id: horizon
    type: single
    question: "On the winding road, BC's extra cost over the expert was fitted as $c \\cdot T^k$ against the horizon $T$. Which exponent did the experiment find, and why?"
    choices:
      - text: "About 2: the chance of having left the data grows with $t$, and every later step of a lost episode costs."
        correct: true
        feedback: "Right. With a per-step chance $\\epsilon$ of leaving the data, step $t$ is lost with probability about $\\epsilon t$, and summing over $t$ gives $\\epsilon T^2/2$: the quadratic bound of Ross and Bagnell."
      - text: "About 1: each step has the same small chance of an error."
        correct: false
        feedback: "That would hold if errors did not compound. Here an error moves the clone to where it has no data, so later steps keep costing."
      - text: "About 0: the cost gap does not depend on the horizon."
        correct: false
        feedback: "The table in the chapter shows the gap rising from about 1 at T = 10 to about 370 at T = 160."
      - text: "About 3: errors multiply at every step."
        correct: false
        feedback: "The fitted exponents are close to 2 (about 2.2 for both 5 and 20 demonstrations)."

  - id: smoothing
    type: single
    question: "The mountain-car clone with one pseudo-count per action reached the flag in only about 41 % of episodes from the expert's own start distribution, but in about 98 % with 0.01 pseudo-counts. Why?"
    choices:
      - text: "The start region is visited only once per demonstration, and one count against three pseudo-counts leaves the expert's action at probability 1/2."
        correct: true
        feedback: "Yes. Where data is thin, smoothing dominates: $(1 + 1)/(1 + 3) = 0.5$. The sampled clone then pushes the wrong way half the time at the start, where building energy matters most."
      - text: "Smaller smoothing makes the clone explore more."
        correct: false
        feedback: "The opposite: less smoothing makes visited cells almost deterministic copies of the expert."
      - text: "The expert itself only succeeds 41 % of the time."
        correct: false
        feedback: "The expert reaches the flag from every standard start (the tests check it)."

  - id: neural
    type: multiple
    question: "On the same 10 road demonstrations, compare the tabular clone with the neural one. Which statements did the experiment support? (Choose all that apply.)"
    choices:
      - text: "The network's cost from a wide start is far below the table's."
        correct: true
        feedback: "Yes: it generalises across positions, steering back towards the lane from positions the table never saw."
      - text: "The network keeps following the road after step 50, beyond the horizon it was trained on."
        correct: false
        feedback: "No: its per-step cost rises more than tenfold after step 50. It cannot know how the road continues."
      - text: "The table is undefined for t >= 50, because its states are (t, x) cells of the training horizon."
        correct: true
        feedback: "Yes: a table has no entry, and so no answer at all, for states outside its grid."
