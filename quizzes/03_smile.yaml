chapter: 3
title: SMILe
questions:
  - id: expert-influence
    type: single
    question: In SMILe, what happens to the expert's influence on data collection as iterations increase?
    choices:
      - text: "It grows, so that later rounds are safer."
        correct: false
        feedback: "The opposite: later rounds are driven more and more by the learned components."
      - text: "It decays geometrically: in round k the expert acts with probability $(1-\\beta)^{k-1}$."
        correct: true
        feedback: "Yes: a gradual hand-off from the expert to the learned mixture."
      - text: "The expert is removed after the first round, as in the book's DAgger."
        correct: false
        feedback: "That is the book's DAgger (`expert_prob` = 0 from round 1), and SMILe's extreme β = 1; in general SMILe hands over gradually."
      - text: "It stays constant at β."
        correct: false
        feedback: "β is the rate of decay, not the expert's share."

  - id: weights
    type: numeric
    question: "With β = 0.5 and 3 components, what is the weight $w_1$ of the first component in the final mixture? (Two decimals.)"
    answer: 0.571
    tolerance: 0.006
    feedback_correct: "Right: $w \\propto (1, 0.5, 0.25)$, so $w_1 = 1/1.75 \\approx 0.57$."
    feedback_wrong: "Weights are proportional to $(1-\\beta)^{i-1}$ for $i = 1, 2, 3$; normalise them to sum to 1."

  - id: data-vs-policies
    type: single
    question: "What does SMILe aggregate, where DAgger aggregates data?"
    choices:
      - text: "Policies: each round trains a new component on that round's fresh data and adds it to a mixture."
        correct: true
        feedback: "Yes: no dataset grows; the mixture does."
      - text: "Rewards: each round estimates a reward and plans with it."
        correct: false
        feedback: "That is inverse RL (chapters 4–5)."
      - text: "Gradients: each round takes one gradient step on the union of all data."
        correct: false
        feedback: "SMILe never trains on the union; every component sees only its own round."

  - id: vs-dagger
    type: single
    question: "With the same number of expert queries on the road, why did SMILe's mixture cost more than DAgger's policy?"
    choices:
      - text: "SMILe uses fewer expert queries."
        correct: false
        feedback: "The budgets were matched exactly: the same rounds and the same number of labelled states per round."
      - text: "SMILe ignores the expert's labels."
        correct: false
        feedback: "Every component is trained on expert labels."
      - text: "Here each SMILe component is a table fitted on one round's data only, and a table cannot generalise beyond its data; DAgger's single policy learns from all of it."
        correct: true
        feedback: "Yes. The coarser 12-bin table, which generalises more, narrows the gap (cost about 25 against 7 at 6000 queries, from about 51 against 7 with 24 bins)."

  - id: beta-tradeoff
    type: multiple
    question: "What did the β sweep show? (Choose all that apply.)"
    choices:
      - text: "A small β keeps training safer."
        correct: true
        feedback: "Yes: the costliest collection round cost about 7.5 at β = 0.1 against about 32 at β = 0.9."
      - text: "The smallest β gave the best final mixture, since the expert stayed in charge longest."
        correct: false
        feedback: "No: at β = 0.1 the components were trained mostly on expert-driven states, and the final mixture cost about 27, more than at β = 0.3 (about 20)."
      - text: "The largest β gave the best final mixture."
        correct: false
        feedback: "No: the lowest mean, about 20, was in between, at β = 0.3, within the spread across seeds of β = 0.6 (about 21) and of β = 0.9 (about 23); only β = 0.1 was clearly worse."
      - text: "A small β keeps the expert in charge longer (it executed about 78 % of the actions at β = 0.1)."
        correct: true
        feedback: "Yes: a slow hand-off."

  - id: book-beta
    type: single
    question: "The book suggests $\\beta \\approx d^{-3}$; on the road ($d = 50$) that is $\\beta = 8 \\times 10^{-6}$. What did the chapter's run with it show?"
    choices:
      - text: "It gave the best final mixture of all the β tried, at the price of many expert labels."
        correct: false
        feedback: "The labels were the same (6 rounds of 1,000); the final cost, about 32, was worse than at β = 0.3 (about 20)."
      - text: "After 6 rounds the expert still acts with probability above 0.9999, so every component learns only the expert's states; the hand-off would first reach one half after about 87,000 rounds."
        correct: true
        feedback: "Yes: every component is trained like behavioral cloning, on the expert's states, one table per round, mixed per step; the final mixture costs about 32, against about 20 at β = 0.3. The suggestion serves the analysis, which allows many rounds of small steps."
      - text: "The learner took over after the first round."
        correct: false
        feedback: "The opposite: with so small a β the expert executes almost every action in every affordable round."
