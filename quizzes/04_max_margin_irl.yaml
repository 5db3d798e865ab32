chapter: 4
title: Max-margin IRL
questions:
  - id: maximum-margin
    type: single
    question: What is the "maximum margin" in max-margin IRL?
    choices:
      - text: "The difference between the highest and the lowest reward of any state."
        correct: false
        feedback: "The margin is between policies' expected rewards, and the weights are normalised so it cannot be inflated by scaling."
      - text: "The largest gap between the expert's actions and the learner's actions at any state."
        correct: false
        feedback: "Max-margin IRL compares whole policies through their feature expectations, never actions state by state."
      - text: "The largest amount $t$ by which the expert's expected reward $\\phi^\\top\\mu_E$ beats every competitor's $\\phi^\\top\\mu_i$, over reward weights with $\\|\\phi\\|_2 \\le 1$."
        correct: true
        feedback: "Yes: a margin in feature-expectation space, maximised over rewards, minimised over competitors."
      - text: "The distance between the two classes of states an SVM separates, expert states and other states."
        correct: false
        feedback: "The SVM analogy is between the expert's $\\mu_E$ and the competitors' $\\mu_i$, not between states."

  - id: feature-expectation
    type: numeric
    question: "A policy stays forever in a state whose only feature is 1. With $\\gamma = 0.9$, what is its feature expectation $\\mu$?"
    answer: 10
    tolerance: 0.01
    feedback_correct: "Right: $1 + \\gamma + \\gamma^2 + \\dots = 1/(1-\\gamma) = 10$."
    feedback_wrong: "Sum the discounted counts $\\sum_t \\gamma^t \\beta(s_t)$ with $\\beta = 1$ at every step."

  - id: what-is-returned
    type: single
    question: "What does max-margin IRL (as this course implements it) hand back as the apprentice's policy?"
    choices:
      - text: "A mixture of the competitor policies, with weights $\\lambda$ on the simplex that bring $\\sum_i \\lambda_i \\mu_i$ closest to $\\mu_E$ in the sense its margin measures."
        correct: true
        feedback: "Yes. In the room of the ambiguity example that mixture goes left and right half the time each, like the expert, while the optimal policy of the final $\\phi$ takes one side or never leaves the start. Without a sign constraint \"closest\" is the Euclidean distance; with $\\phi \\ge 0$ it counts only the features on which the mixture falls short of the expert."
      - text: "The optimal policy of the last reward weights $\\phi$."
        correct: false
        feedback: "The last $\\phi$ need not make the expert's behaviour its optimum: with $\\phi \\ge 0$ its planner never left the start square."
      - text: "The expert's demonstrations, replayed."
        correct: false
        feedback: "The apprentice acts by planning, which is what lets it act in states the demonstrations never visited."

  - id: few-trajectories
    type: single
    question: "On the 32 × 32 grid, from one expert trajectory the apprentice reached more than 80 % of the expert's value while cloning reached under a quarter of it. Why?"
    choices:
      - text: "The expert's trajectory covers most of the grid."
        correct: false
        feedback: "One trajectory visits a small part of the grid; that is why the cell-by-cell clone acts at random almost everywhere."
      - text: "The demonstrations only have to reveal which macrocells pay; planning on that reward gives good actions in the cells the expert never visited."
        correct: true
        feedback: "Yes: 64 reward weights generalise across 1,024 cells, a table of actions does not."
      - text: "Max-margin IRL uses more expert data than cloning."
        correct: false
        feedback: "Both saw exactly the same trajectory; IRL also uses the model of the dynamics to plan."

  - id: ambiguity
    type: multiple
    question: "In the 5 × 5 room, which rewards make the expert's behaviour optimal? (Choose all that apply.)"
    choices:
      - text: "+5 per step on the goal."
        correct: true
        feedback: "Yes: scaling a reward changes no optimal policy, so no method can recover the scale from an optimal expert's behaviour (chapter 5's noise model is what fixes it there)."
      - text: "−1 per step everywhere but the goal."
        correct: true
        feedback: "Yes: the goal reward shifted by a constant, which changes no optimal policy."
      - text: "+1 per step on the goal."
        correct: true
        feedback: "Yes: the true reward."
      - text: "Zero reward everywhere."
        correct: true
        feedback: "Yes: under $R = 0$ every policy is optimal, the degenerate answer of Ng and Russell."

  - id: stopping
    type: single
    question: "Max-margin IRL without a sign constraint on $\\phi$ (Abbeel and Ng's form) stops when the margin $t$ falls to $\\varepsilon$. What does that guarantee?"
    choices:
      - text: "The last competitor is optimal for the true reward."
        correct: false
        feedback: "No single competitor need be; only the mixture comes with a guarantee."
      - text: "The recovered $\\phi$ equals the true reward weights up to scale."
        correct: false
        feedback: "Many rewards explain the same behaviour; the guarantee is about the value of the mixture, not the reward."
      - text: "$\\mu_E$ is within $\\varepsilon$ of the convex hull of the competitors' $\\mu_i$, so some mixture is within $\\varepsilon$ of the expert's value for every reward with $\\|\\phi\\|_2 \\le 1$."
        correct: true
        feedback: "Yes: the best margin over the unit ball equals the distance from $\\mu_E$ to the hull (the chapter measures it); Cauchy–Schwarz turns it into a value bound. With the book's $\\phi \\ge 0$ the margin can be smaller than that distance, and the bound covers only rewards with non-negative weights."
