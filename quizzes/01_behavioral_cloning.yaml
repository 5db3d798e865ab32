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
      - text: How long the clone was trained.
        correct: false
        feedback: "Tabular cloning has no training time at all (it counts), and a network trained forever still knows nothing about states it never saw."
      - text: The reward the expert received in that state.
        correct: false
        feedback: "Behavioral cloning never sees a reward; it only sees (state, action) pairs."
      - text: How many actions the environment has.
        correct: false
        feedback: "The action count sets the size of the table, not where its entries are trustworthy."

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
      - text: "maximising the entropy of $\\pi_\\theta$"
        correct: false
        feedback: "Maximum entropy would push the policy towards uniform, away from the expert."
      - text: "minimising the squared error between $\\pi_\\theta$ and the expert's reward"
        correct: false
        feedback: "There is no reward in behavioral cloning."
      - text: "running value iteration on the demonstrations"
        correct: false
        feedback: "Value iteration needs a reward and a model; cloning is supervised learning."
      - text: "minimising the cross-entropy loss $-\\frac1m \\sum_i \\log \\pi_\\theta(a^{(i)} \\mid s^{(i)})$"
        correct: true
        feedback: "Yes: the logarithm turns the product into a sum and, being increasing, keeps the maximiser; the minus sign turns maximising into minimising, and dividing by $m$ changes nothing."

  - id: horizon
    type: single
    question: "On the winding road, BC's extra cost over the expert was fitted as $c \\cdot T^k$ against the horizon $T$, for $T$ from 10 to 160. What did the experiment find?"
    choices:
      - text: "About 1: each step has the same small chance of an error."
        correct: false
        feedback: "That would hold if errors did not compound. Here an error moves the clone to where it has no data, so later steps keep costing."
      - text: "About 0: the cost gap does not depend on the horizon."
        correct: false
        feedback: "The table in the chapter shows the gap rising more than fiftyfold from T = 10 to T = 160."
      - text: "A fitted $k$ of about 2 (between 1.5 and 2.5 with 5 and with 20 demonstrations), an average over a curved log-log line: steeper than $T^2$ at short horizons, flatter at long ones."
        correct: true
        feedback: "Right. Averaged over 10–160 the exponent is about 2; locally it lies between about 1.3 and 2.7, highest at short horizons. At short horizons more steps mean more chances to leave the data and a lost clone drifts further each step; at long ones the cost of a step is capped (at most 4 on the road), so the growth slows towards $T$. Ross and Bagnell's bound only caps the gap; an exponent near 2 is an average over a bending curve, not a test of the bound."
      - text: "About 3: errors multiply at every step."
        correct: false
        feedback: "At short horizons the local slope reaches about 2.7, but the fitted exponent over 10–160 is about 2 for both 5 and 20 demonstrations, and at long horizons the growth slows."

  - id: smoothing
    type: single
    question: "With one pseudo-count per action, the mountain-car clone reached the flag within 200 steps in only about 36 % of the episodes from the expert's own starts (about 99 % with 0.01 pseudo-counts), yet given 1000 steps every one of its episodes got there. Why?"
    choices:
      - text: "Smaller smoothing makes the clone explore more."
        correct: false
        feedback: "The opposite: less smoothing makes visited cells almost deterministic copies of the expert."
      - text: "Most visited cells hold only a few expert pairs (a median of six); there three pseudo-counts rival the data, so the sampled clone often pushes the wrong way and builds up energy too slowly for 200 steps."
        correct: true
        feedback: "Yes. A cell with six expert pairs gives the expert's action $(6 + 1)/(6 + 3) \\approx 0.78$. The clone gets there, only slowly: its median episode takes about 200 steps, against about 120 with 0.01 pseudo-counts."
      - text: "The expert itself only succeeds 36 % of the time."
        correct: false
        feedback: "The expert reaches the flag from every standard start the tests try, well within the 200-step limit."
      - text: "The start region has no data, so the clone starts at random."
        correct: false
        feedback: "Every start cell holds at least two expert pairs (the car stays in its start cell for several steps while it gathers speed). The thin cells lie along the whole spiral."

  - id: neural
    type: multiple
    question: "On the same 10 road demonstrations, compare the tabular clone with the neural one. Which statements did the experiment support? (Choose all that apply.)"
    choices:
      - text: "The table has learned nothing for t >= 50, because its states are the (t, x) cells of the training horizon."
        correct: true
        feedback: "Yes: a table has no entry for states outside its grid. (The package's discretiser would silently put such a state in the last column, t = 49, which is why the experiment does not evaluate the table there.)"
      - text: "The network's cost from a wide start is far below the table's."
        correct: true
        feedback: "Yes, though not because it steers back from anywhere: it stays near the data (from a wide start a fifth or less of its steps fall in cells no demonstration visited, against more than two thirds of the table's), and most of the gap is the table's tie-break, which steers left off the data; going straight there instead closes most of it."
      - text: "The network keeps following the road after step 50, beyond the horizon it was trained on."
        correct: false
        feedback: "No: its per-step cost rises several-fold after step 50 (Figure 1.3). The road repeats every 25 steps, so its shape is in the data, but $t \\ge 50$ is an input outside the range the network was trained on."
