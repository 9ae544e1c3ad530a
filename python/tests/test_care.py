"""rotorbeam.care against SciPy: agreement where SciPy is accurate, a smaller residual on the
exported FD SDRE problems, and the solver's reasons as RiccatiError."""

import json

import numpy as np
import pytest
import scipy.linalg

import rotorbeam


def load(path):
    d = json.loads(path.read_text())
    n, m = d["n"], d["m"]
    return (np.array(d["A"], dtype=float).reshape(n, n), np.array(d["B"], dtype=float).reshape(n, m),
            np.array(d["Q"], dtype=float).reshape(n, n), np.array(d["R"], dtype=float).reshape(m, m))


def residual(A, B, Q, R, X):
    return rotorbeam.care_relative_residual(A, B, Q, R, 0.5 * (X + X.T))


def test_same_signature_and_answer_as_scipy_on_a_random_problem():
    rng = np.random.default_rng(14)
    n, m = 8, 2
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((3, n))
    Q = C.T @ C + 0.1 * np.eye(n)
    R = np.diag([1.0, 2.0])
    expected = scipy.linalg.solve_continuous_are(A, B, Q, R)
    result = rotorbeam.care(A, B, Q, R)
    assert result.ok and result.certificate in ("spectral-abscissa", "lyapunov")
    assert np.allclose(result.X, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
    assert np.allclose(result.K, np.linalg.solve(R, B.T @ result.X))
    assert result.closed_loop_spectral_abscissa < 0 or np.isnan(result.closed_loop_spectral_abscissa)
    assert np.array_equal(np.asarray(result), result.X)
    swapped = rotorbeam.solve_continuous_are(A, B, Q, R)  # the drop-in
    assert isinstance(swapped, np.ndarray) and np.array_equal(swapped, result.X)
    # A scalar R for one input, as SciPy accepts a 1×1.
    one = rotorbeam.care(A, B[:, :1], Q, 3.0)
    assert np.allclose(one.X, scipy.linalg.solve_continuous_are(A, B[:, :1], Q, [[3.0]]), rtol=1e-9)


@pytest.mark.parametrize("folder", ["am1", "am5", "fd11"])
def test_agrees_with_scipy_where_scipy_is_accurate(root, folder):
    for path in sorted((root / "bench" / "data" / folder).glob("riccati_t=*.json")):
        A, B, Q, R = load(path)
        X_scipy = scipy.linalg.solve_continuous_are(A, B, Q, R)
        if residual(A, B, Q, R, X_scipy) > 1e-10:
            continue  # SciPy inaccurate here: the next test's case
        result = rotorbeam.care(A, B, Q, R)
        assert result.relative_residual <= 1e-12
        scale = np.linalg.norm(X_scipy)
        assert np.linalg.norm(result.X - X_scipy) <= 1e-6 * scale, path.name


def test_beats_scipys_residual_on_the_fd_sdre_problems(root):
    paths = sorted((root / "bench" / "data" / "fd21").glob("riccati_t=*.json"))
    assert paths
    for path in paths:
        A, B, Q, R = load(path)
        result = rotorbeam.care(A, B, Q, R)
        ours = residual(A, B, Q, R, result.X)
        try:
            theirs = residual(A, B, Q, R, scipy.linalg.solve_continuous_are(A, B, Q, R))
        except (np.linalg.LinAlgError, ValueError):
            theirs = np.inf  # SciPy gave up
        assert ours <= 1e-12, path.name
        assert ours < theirs, f"{path.name}: rotorbeam {ours:.3g}, SciPy {theirs:.3g}"


def test_newton_from_a_start(root):
    A, B, Q, R = load(root / "bench" / "data" / "am5" / "riccati_t=0.25.json")
    A2, B2, Q2, R2 = load(root / "bench" / "data" / "am5" / "riccati_t=0.251.json")
    start = rotorbeam.care(A, B, Q, R)
    warm = rotorbeam.care(A2, B2, Q2, R2, method="newton", initial=start.X)
    assert warm.ok and warm.method in ("newton", "chord", "reused", "extrapolated")
    cold = rotorbeam.care(A2, B2, Q2, R2)
    assert np.allclose(warm.X, cold.X, rtol=1e-8, atol=0)
    from_gain = rotorbeam.care(A2, B2, Q2, R2, method="newton-kleinman", initial=start.K)
    assert from_gain.ok
    with pytest.raises(rotorbeam.ConfigError, match="needs initial"):
        rotorbeam.care(A, B, Q, R, method="newton")


def test_failures_raise_riccati_error_with_the_reason():
    A = np.diag([1.0, -1.0])  # the unstable mode is not controllable
    B = np.array([[0.0], [1.0]])
    with pytest.raises(rotorbeam.RiccatiError) as raised:
        rotorbeam.care(A, B, np.eye(2), np.eye(1))
    assert raised.value.status == "not_stabilizable"
    assert isinstance(raised.value, np.linalg.LinAlgError)  # as SciPy's except clauses expect
    assert "not_stabilizable" in str(raised.value)
    failed = rotorbeam.care(A, B, np.eye(2), np.eye(1), check=False)
    assert not failed.ok and failed.message
    with pytest.raises(rotorbeam.RiccatiError) as raised:
        rotorbeam.care(np.eye(2), np.eye(2), np.eye(2), -np.eye(2))
    assert raised.value.status == "singular_or_indefinite_R"
    with pytest.raises(rotorbeam.ConfigError, match="shapes"):
        rotorbeam.care(np.eye(2), np.eye(3), np.eye(2), np.eye(3))


# --- The Riccati differential equation (docs/model.md §16) ---------------------------------------

def test_riccati_differential_scalar_tanh():
    # a = 0, b = q = r = 1, Q_f = 0: X(t) = tanh(t_f − t).
    t_f = 3.0
    times = np.linspace(0.0, t_f, 31)
    stack = rotorbeam.solve_riccati_differential([[0.0]], [[1.0]], [[1.0]], [[1.0]], [[0.0]], t_f, times)
    assert isinstance(stack, np.ndarray) and stack.shape == (31, 1, 1)
    assert np.max(np.abs(stack[:, 0, 0] - np.tanh(t_f - times))) <= 1e-12
    steps = rotorbeam.solve_riccati_differential(0.0, 1.0, 1.0, 1.0, 0.0, t_f, times, method="hamiltonian-steps")
    assert np.max(np.abs(steps[:, 0, 0] - np.tanh(t_f - times))) <= 1e-12


@pytest.mark.parametrize("folder", ["am1", "am5"])
def test_riccati_differential_long_horizon_is_scipys_care(root, folder):
    A, B, Q, R = load(root / "bench" / "data" / folder / "riccati_t=0.5.json")
    X_inf = scipy.linalg.solve_continuous_are(A, B, Q, R)
    closed_loop = A - B @ np.linalg.solve(R, B.T @ X_inf)
    sigma = np.min(np.abs(np.linalg.eigvals(closed_loop).real))  # slowest closed-loop rate [1/s]
    n = A.shape[0]
    X0 = rotorbeam.solve_riccati_differential(A, B, Q, R, np.zeros((n, n)), 20 / sigma, [0.0])[0]
    assert np.allclose(X0, X0.T)
    assert np.linalg.norm(X0 - X_inf) <= 1e-8 * np.linalg.norm(X_inf)


def test_riccati_differential_bad_input():
    with pytest.raises(ValueError, match="horizon"):
        rotorbeam.solve_riccati_differential(0.0, 1.0, 1.0, 1.0, 0.0, 0.0, [0.0])
    with pytest.raises(ValueError, match="outside"):
        rotorbeam.solve_riccati_differential(0.0, 1.0, 1.0, 1.0, 0.0, 1.0, [2.0])
    with pytest.raises(ValueError, match="positive semidefinite"):
        rotorbeam.solve_riccati_differential(0.0, 1.0, 1.0, 1.0, -1.0, 1.0, [0.0])
    with pytest.raises(ValueError, match="method"):
        rotorbeam.solve_riccati_differential(0.0, 1.0, 1.0, 1.0, 0.0, 1.0, [0.0], method="euler")


def test_care_command_horizon_writes_the_trajectory(tmp_path):
    import os
    import subprocess

    cli = os.environ.get("ROTORBEAM_CLI")
    if not cli:
        pytest.skip("ROTORBEAM_CLI not set")
    problem = tmp_path / "scalar.json"
    problem.write_text(json.dumps({"A": [[0]], "B": [[1]], "R": [[1]], "Q": [[1]], "Qf": [[0]]}))
    out = subprocess.run([cli, "care", str(problem), "--horizon", "2", "--samples", "5"],
                         capture_output=True, text=True, check=True)
    result = json.loads(out.stdout)
    assert result["status"] == "success" and result["horizon"] == 2
    assert abs(result["X"][0][0] - np.tanh(2.0)) <= 1e-12
    assert result["times"] == [0, 0.5, 1, 1.5, 2]
    assert np.allclose(np.array(result["X_t"])[:, 0, 0], np.tanh(2.0 - np.array(result["times"])), atol=1e-12)
    assert np.allclose(result["X_infinity"], [[1.0]])
