import numpy as np
import pytest

from ilcourse.exercises import check
from ilcourse.learners import behavioral_clone_tabular
from ilcourse.quiz import QUIZ_MIME, record_answers

from .conftest import quiz_key


def test_reference_passes_and_stub_is_not_attempted():
    report = check(
        "behavioral_clone_tabular",
        lambda demos, n_states, n_actions: behavioral_clone_tabular(demos, n_states, n_actions),
    )
    assert report.status == "passed" and report.n_passed == report.n_cases >= 5

    def stub(demos, n_states, n_actions):
        raise NotImplementedError

    assert check("behavioral_clone_tabular", stub).status == "not attempted"
    assert check("behavioral_clone_tabular", None).status == "not attempted"


def test_wrong_and_crashing_solutions_fail_case_by_case_with_hints():
    def no_smoothing(demos, n_states, n_actions):
        counts = np.zeros((n_states, n_actions))
        for s, a in demos:
            counts[s, a] += 1
        return counts / np.maximum(counts.sum(axis=1, keepdims=True), 1)

    report = check("behavioral_clone_tabular", no_smoothing)
    assert report.status == "failed" and report.n_passed < report.n_cases
    failed = [r for r in report.results if not r.passed]
    assert all(r.detail for r in failed)
    crashing = check("behavioral_clone_tabular", lambda demos, n_states, n_actions: 1 / 0)
    assert crashing.status == "failed" and "ZeroDivisionError" in crashing.results[0].detail
    assert "FAIL" in report._repr_mimebundle_()["text/plain"]
    with pytest.raises(KeyError, match="no exercise named"):
        check("nope", no_smoothing)


def test_a_function_that_changes_its_input_is_checked_against_the_untouched_case():
    def clears_then_uniform(demos, n_states, n_actions):
        demos.clear()  # the reference, computed afterwards, must still see the data
        return np.full((n_states, n_actions), 1 / n_actions)

    def right_then_clears(demos, n_states, n_actions):
        result = behavioral_clone_tabular(demos, n_states, n_actions)
        demos.clear()
        return result

    uniform = check("behavioral_clone_tabular", clears_then_uniform)
    assert [r.passed for r in uniform.results] == [
        r.name == "no data at all" for r in uniform.results
    ]
    assert check("behavioral_clone_tabular", right_then_clears).status == "passed"


def test_recorded_quiz_answers_are_scored():
    key = quiz_key(1)
    wrong = key["smoothing"] % 4 + 1  # another of its four choices
    answers = {"reliability": key["reliability"], "mle-counts": 0.57, "neural": key["neural"]}
    rec = record_answers(1, {**answers, "smoothing": wrong})
    assert rec.record() == {"chapter": 1, "answered": 4, "correct": 3, "total": 6}
    assert rec.wrong == ("smoothing",)
    # The output carries the answers alone (the grader scores them again), never a score.
    assert rec._repr_mimebundle_()[1] == {
        QUIZ_MIME: {"chapter": 1, "answers": {**answers, "smoothing": wrong}}
    }
    with pytest.raises(ValueError, match="has no question"):
        record_answers(1, {"nope": 1})


def test_feature_expectation_exercise_accepts_a_linear_solve_and_rejects_truncation():
    def solve(T, policy, p0, features, gamma):
        P = np.einsum("sa,sat->st", policy, T)
        return np.linalg.solve(np.eye(len(p0)) - gamma * P.T, p0) @ features

    def truncated(T, policy, p0, features, gamma):
        P, d, mu = np.einsum("sa,sat->st", policy, T), p0.copy(), 0.0
        for t in range(1000):  # exact enough for gamma = 0.9, not for 0.99
            mu, d = mu + gamma**t * d @ features, d @ P
        return mu

    assert check("feature_expectations", solve).status == "passed"
    report = check("feature_expectations", truncated)
    assert report.status == "failed" and [r.name for r in report.results if not r.passed] == [
        "γ close to 1"
    ]


def test_soft_value_iteration_exercise_needs_a_stable_log_sum_exp():
    def stable(R, T, gamma, n_iters):
        V = np.zeros(R.shape[0])
        for _ in range(n_iters):
            Q = R + gamma * T @ V
            m = Q.max(axis=1)
            V = m + np.log(np.exp(Q - m[:, None]).sum(axis=1))
        return V

    def naive(R, T, gamma, n_iters):
        V = np.zeros(R.shape[0])
        for _ in range(n_iters):
            V = np.log(np.exp(R + gamma * T @ V).sum(axis=1))
        return V

    assert check("soft_value_iteration", stable).status == "passed"
    with np.errstate(over="ignore"):
        report = check("soft_value_iteration", naive)
    assert [r.name for r in report.results if not r.passed] == ["large rewards"]


def test_gail_exercise_needs_the_expert_labelled_one_and_a_stable_softplus():
    def stable(expert_logits, learner_logits):
        return np.logaddexp(0, -expert_logits).mean() + np.logaddexp(
            0, learner_logits
        ).mean(), np.logaddexp(0, learner_logits)

    def naive(expert_logits, learner_logits):
        d_e, d_l = 1 / (1 + np.exp(-expert_logits)), 1 / (1 + np.exp(-learner_logits))
        return -np.log(d_e).mean() - np.log(1 - d_l).mean(), -np.log(1 - d_l)

    def learner_labelled_one(
        expert_logits, learner_logits
    ):  # D = P(learner): Ho & Ermon's convention, not the course's
        return np.logaddexp(0, expert_logits).mean() + np.logaddexp(
            0, -learner_logits
        ).mean(), np.logaddexp(0, -learner_logits)

    assert check("gail_loss_and_reward", stable).status == "passed"
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        failed = [r.name for r in check("gail_loss_and_reward", naive).results if not r.passed]
    assert failed == ["a confident discriminator (logits of size 40)", "logits of size 800"]
    swapped = check("gail_loss_and_reward", learner_labelled_one)
    assert "a discriminator that is right (expert logits high, learner's low)" in [
        r.name for r in swapped.results if not r.passed
    ]


def test_ddpm_exercise_catches_an_off_by_one_level_and_noise_at_the_last_step():
    def schedule(K):
        f = np.cos((np.arange(K + 1) / K + 0.008) / 1.008 * np.pi / 2) ** 2
        betas = np.minimum(1 - f[1:] / f[:-1], 0.999)
        return betas, np.cumprod(1 - betas)

    def solve(x0, k, noise, z, eps_hat, K, level_shift=0, last_noise=False):
        betas, ab = schedule(K)
        i = min(k + level_shift, K) - 1
        prev = ab[i - 1] if i > 0 else 1.0
        x_k = np.sqrt(ab[i]) * x0 + np.sqrt(1 - ab[i]) * noise
        mean = (x_k - betas[i] / np.sqrt(1 - ab[i]) * eps_hat) / np.sqrt(1 - betas[i])
        if (
            i == 0
        ):  # the last step returns its mean; the wrong variant adds noise of variance beta_1 there
            return x_k, mean + (np.sqrt(betas[0]) * z if last_noise else 0)
        return x_k, mean + np.sqrt((1 - prev) / (1 - ab[i]) * betas[i]) * z

    assert check("ddpm_forward_and_reverse", solve).status == "passed"
    shifted = check("ddpm_forward_and_reverse", lambda **kw: solve(**kw, level_shift=1))
    assert [r.name for r in shifted.results if r.passed] == [
        "the noisiest level"
    ]  # alpha_bar[k] instead of alpha_bar[k - 1]
    noisy = check("ddpm_forward_and_reverse", lambda **kw: solve(**kw, last_noise=True))
    assert [r.name for r in noisy.results if not r.passed] == [
        "the first level (no noise added on the way back)"
    ]


def test_bradley_terry_exercise_catches_a_naive_log_and_a_flipped_gradient():
    from scipy.special import expit

    def stable(theta, delta, labels):
        m = delta @ theta
        loss = np.mean(labels * np.logaddexp(0, -m) + (1 - labels) * np.logaddexp(0, m))
        return loss, delta.T @ (expit(m) - labels) / len(labels)

    def naive(theta, delta, labels):
        m = delta @ theta
        loss = -np.mean(
            labels * np.log(1 / (1 + np.exp(-m))) + (1 - labels) * np.log(1 / (1 + np.exp(m)))
        )
        return loss, delta.T @ (expit(m) - labels) / len(labels)

    assert check("bradley_terry_loss_and_grad", stable).status == "passed"
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        failed = [
            r.name for r in check("bradley_terry_loss_and_grad", naive).results if not r.passed
        ]
    assert failed == ["large margins (returns differing by hundreds)"]
    flipped = check(
        "bradley_terry_loss_and_grad",
        lambda theta, delta, labels: (
            stable(theta, delta, labels)[0],
            -stable(theta, delta, labels)[1],
        ),
    )
    assert not any(
        r.passed for r in flipped.results
    )  # a gradient of the wrong sign fails every case


def test_horizon_cost_exercise_catches_an_off_by_one_horizon_and_a_discount():
    def solve(P, cost, p0, policy, T, extra=0, gamma=1.0):
        d, total = np.asarray(p0, dtype=float), 0.0
        for t in range(T + extra):
            total += gamma**t * (d @ cost)
            d = np.einsum("s,sa,sat->t", d, policy, P)
        return total

    assert check("expected_horizon_cost", solve).status == "passed"
    longer = check("expected_horizon_cost", lambda **kw: solve(**kw, extra=1))
    assert [r.name for r in longer.results if r.passed] == [
        "a chain into a free dock"
    ]  # one step too many costs nothing only in the dock
    discounted = check("expected_horizon_cost", lambda **kw: solve(**kw, gamma=0.95))
    assert [r.name for r in discounted.results if r.passed] == [
        "one step"
    ]  # the cost over a horizon is not discounted
