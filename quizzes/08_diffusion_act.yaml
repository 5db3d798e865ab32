chapter: 8
title: Diffusion Policy and ACT
questions:
  - id: why-chunks
    type: single
    question: Why do Diffusion Policy and ACT use action chunks (predicting multiple future actions at once)?
    choices:
      - text: "Chunks alone solve the averaging problem, so any loss works once the policy predicts chunks."
        correct: false
        feedback: "No: MSE BC on 16-step chunks averages the left and right chunks into one that drives straight at the obstacle, and it collided in almost every episode. Chunks need a multimodal model (diffusion, or a committed decoder) to pay off."
      - text: "A chunk commits the robot to one coherent motion for several steps: the policy decides once per chunk instead of at every step, so it cannot flip between modes or react to every fluctuation, and fewer decisions leave fewer chances for errors to compound."
        correct: true
        feedback: "Yes. In the chapter, Diffusion Policy decides which side to take when it samples its first chunk and then executes 8 steps of it; from a single step (H = 1) it has to decide again at every step."
      - text: "A chunk lets the policy see future observations before it acts."
        correct: false
        feedback: "A chunk is predicted from the past T_o observations only; the later actions of a chunk are executed open-loop, without looking at the new observations."
      - text: "Predicting sixteen actions with one network evaluation makes training sixteen times faster."
        correct: false
        feedback: "Training time is not the point; the point is what the robot does with a committed plan."

  - id: mse-average
    type: numeric
    question: "From the start $(0, -1)$ the expert commands $(-0.51, 0.86)$ (left) or $(0.51, 0.86)$ (right), each half the time. What is the length $\\|a^*\\|$ of the action that minimises the expected squared error? (Two decimals.)"
    answer: 0.86
    tolerance: 0.006
    feedback_correct: "Right: the minimiser of $\\mathbb E\\|a - a_E\\|^2$ is the mean $(0, 0.86)$: straight ahead into the obstacle — neither of the two things the expert does."
    feedback_wrong: "The squared error is minimised by the mean of the targets: average the two vectors, then take the length."

  - id: forward-process
    type: numeric
    question: "The forward process has $x_k = \\sqrt{\\bar\\alpha_k}\\, x_0 + \\sqrt{1 - \\bar\\alpha_k}\\, \\varepsilon$. With $\\bar\\alpha_k = 0.36$, an action $x_0 = 1$ and noise $\\varepsilon = 0.5$, what is $x_k$?"
    answer: 1.0
    tolerance: 0.005
    feedback_correct: "Right: $0.6 \\cdot 1 + 0.8 \\cdot 0.5 = 1.0$. The network is trained to recover $\\varepsilon = 0.5$ from $x_k$, $k$ and the observation."
    feedback_wrong: "$\\sqrt{0.36} = 0.6$ and $\\sqrt{1 - 0.36} = 0.8$; then $0.6 \\cdot 1 + 0.8 \\cdot 0.5$."

  - id: act-sides
    type: single
    question: "ACT is run with $z = 0$, a deterministic decoder. What decides on which side it passes the obstacle in an episode?"
    choices:
      - text: "Temporal ensembling averages a left and a right chunk into a path around the obstacle."
        correct: false
        feedback: "Averaging a left and a right chunk gives a chunk down the middle, into the obstacle: ensembling only helps when the overlapping chunks agree on the side."
      - text: "z = 0 is a random draw from the prior, different in every episode."
        correct: false
        feedback: "z = 0 is the prior's mean, the same vector every time: at inference ACT is deterministic."
      - text: "The start position: the decoder maps each observation to one chunk, so the side is a function of the start, and training decides which starts go left and which go right."
        correct: true
        feedback: "Yes. The KL term pushed the latent to carry almost nothing (posterior collapse), so the decoder became a deterministic chunk regressor; from one start it always takes the same side. How the starts split depends on where training puts the boundary between left and right: across the chapter's three training seeds ACT's rarer side took from 13 % to 35 % of the episodes, while Diffusion Policy's stayed near half on every seed."
      - text: "The latent z carries the side, as it was designed to."
        correct: false
        feedback: "That is the design, but the chapter measures the KL term below 1e-3 nats: the encoder's output is almost the prior whatever the chunk, so z carries no side."

  - id: denoising-steps
    type: single
    question: "A diffusion policy trained with K = 100 noise levels is sampled with DDIM using fewer steps. What changes?"
    choices:
      - text: "The time per chunk falls about in proportion to the number of steps (one network evaluation each, plus a small fixed overhead); with too few steps the samples are poor and the robot fails."
        correct: true
        feedback: "Yes: in the chapter's sweep, 10 steps are roughly ten times cheaper than the 100-step chain and lose a few points of success, and one or two steps fail completely."
      - text: "Nothing: DDIM with one step gives the same samples as the full DDPM chain."
        correct: false
        feedback: "DDIM is deterministic given the starting noise, and each step assumes the network's estimate of $x_0$ is good: from pure noise in one step it is not."
      - text: "The network must be retrained for every number of steps."
        correct: false
        feedback: "DDIM reuses the network trained for DDPM; only the sampler changes."

  - id: ensembling-weight
    type: numeric
    question: "Temporal ensembling with $m = 0.1$ averages two predictions for the current step with weights $w_i \\propto e^{-m i}$, $i = 0$ the older one. What weight does the older prediction get? (Three decimals.)"
    answer: 0.525
    tolerance: 0.001
    feedback_correct: "Right: $1 / (1 + e^{-0.1}) \\approx 0.525$. ACT's weights favour the older predictions, made when the step was further ahead."
    feedback_wrong: "Normalise $e^{0} = 1$ and $e^{-0.1} \\approx 0.905$: the older prediction gets $1 / (1 + 0.905)$."

  - id: mse-single
    type: single
    question: "Trained with three different seeds (each with its own 100 demonstrations), MSE BC on single actions reached the goal in 92 %, 84 % and 41 % of the episodes. What makes it so fragile?"
    choices:
      - text: "The expert's demonstrations were worse for the training seeds with low success."
        correct: false
        feedback: "Every demonstration of every seed reaches the goal; Diffusion Policy and ACT trained on the same demonstrations succeed."
      - text: "Its first actions are a blend of left and right, nearly straight at the obstacle; whether it clears the obstacle depends on how much that blend happens to lean to one side and how quickly its own motion amplifies the lean — details of training that the training seed decides."
        correct: true
        feedback: "Yes: the least-squares policy sits at an unstable balance point between the modes. Feedback breaks the tie in some trainings and too late in others; a multimodal model (Diffusion Policy: at least 99 % on every seed) picks a side on purpose."
      - text: "Three seeds of 100 episodes cannot tell 92 % from 41 %; the differences are noise of the evaluation."
        correct: false
        feedback: "All three use the same 100 evaluation starts; a gap of 51 points in 100 episodes is far beyond sampling noise. The trained policies differ."
      - text: "It learned both modes but switches between them at random."
        correct: false
        feedback: "A least-squares regressor is deterministic and returns one action per observation, the conditional mean; it has no second mode to switch to."
