chapter: 2
title: DAgger
questions:
  - id: what-added
    type: single
    question: What does DAgger add to the training dataset at each iteration?
    choices:
      - text: Only the states where the learner's action differed from the expert's.
        correct: false
        feedback: "DAgger labels every visited state; states where the learner was already right still anchor the policy there."
      - text: Fresh expert demonstrations from the expert's own start distribution.
        correct: false
        feedback: "More demonstrations add states near the expert's paths (in the chapter, BC with DAgger's label budget improves but stays far below DAgger with the table); DAgger adds the states the learner itself reaches."
      - text: The states the current learned policy visited, each labelled with the expert's action.
        correct: true
        feedback: "Yes: $\\mathcal D_N = \\mathcal D_{N-1} \\cup \\{(s, \\pi^*(s)) : s \\in \\mathrm{rollout}(\\pi_{N-1})\\}$, then $\\pi_N = \\mathrm{BC}(\\mathcal D_N)$. The data comes from where the learner goes, the labels from the expert."
      - text: The states the learner visited, labelled with the learner's own actions.
        correct: false
        feedback: "That would teach the learner its own mistakes. The whole point is to ask the expert what should have been done there."

  - id: expert-access
    type: single
    question: What does DAgger need that behavioral cloning does not?
    choices:
      - text: A differentiable model of the dynamics.
        correct: false
        feedback: "DAgger only needs to run the environment and to query the expert."
      - text: An expert that can be asked for the right action in any state, during training.
        correct: true
        feedback: "Right: an interactive expert (a person at a console, a planner, a simulator with privileged information)."
      - text: The expert's reward function.
        correct: false
        feedback: "DAgger never uses a reward; it only needs action labels."

  - id: horizon-exponents
    type: single
    question: "On the winding road the chapter fitted the extra cost over the expert as $c \\cdot T^k$. What did it find?"
    choices:
      - text: "BC: k about 2; DAgger: k about 1."
        correct: true
        feedback: "Yes (about 2.0 and 1.1), consistent with the quadratic bound for BC (Ross & Bagnell 2010) and the linear one for DAgger (Ross, Gordon & Bagnell 2011). The bounds are upper bounds, the fit covers five horizons, and BC's curve flattens at the longest ones."
      - text: "Both about 1."
        correct: false
        feedback: "BC's gap grows from about 1.4 to about 370 as T goes from 10 to 160: slope about 2."
      - text: "Both about 2."
        correct: false
        feedback: "DAgger's curve is much flatter: its gap at T = 160 is about 3.6, BC's about 370."

  - id: beta
    type: single
    question: "In this course (as in Ross et al. and the imitation library), DAgger's β is..."
    choices:
      - text: "the learning rate of the retraining step."
        correct: false
        feedback: "β mixes the policies that collect data; it has nothing to do with the optimiser."
      - text: "the probability of executing the learner's action; the book's default is 1."
        correct: false
        feedback: "Same policy, opposite wording; in our convention β is the expert's share, and the book's DAgger runs the learner alone (β = 0)."
      - text: "the probability of executing the expert's action while collecting a round; the book's default is 0 from round 1 on."
        correct: true
        feedback: "Right. The imitation library uses the same meaning but lowers β linearly from 1 to 0 over its first rounds by default."

  - id: mountain-car
    type: numeric
    question: "On MountainCar, from the expert's own starts, BC's sampled clone reached the flag in fewer than half of the episodes. What share did DAgger reach after its 9 rounds of learner states? (As a fraction, two decimals.)"
    answer: 0.89
    tolerance: 0.03
    feedback_correct: "Yes, about 0.89. In the chapter's run DAgger adds no labels in the table cells that contain the expert's start states (they keep the demonstrations' labels); its labels lie in states the learner reached from starts spread over the whole box, some of them on the way from the expert's starts to the flag."
    feedback_wrong: "Look at the MountainCar table of the chapter: the DAgger column, expert start."

  - id: cost-rounds
    type: multiple
    question: "Which statements does the chapter's round-by-round table on the road support? (Choose all that apply.)"
    choices:
      - text: "Every round cuts the cost by about the same share."
        correct: false
        feedback: "No: the fall is uneven. The largest cut (round 3 to round 4) more than halves the cost, the smallest (round 1 to round 2) is under a tenth. Progress is not guaranteed round by round, only for the best policy and on average."
      - text: "Every round after round 0 adds 250 expert queries."
        correct: true
        feedback: "Yes: each of the 9 learner rounds labels the 250 states the learner visited; round 0's 500 labels are the 10 demonstrations."
      - text: "The cost from the wide start falls from about 96 (round 0, which is BC) to about 7."
        correct: true
        feedback: "Yes, approaching the expert's cost of about 5.9 from that start."
