"""The cluster-robust covariance against Monte Carlo on a straight-line fit."""

from __future__ import annotations

import numpy as np

from core.geometry.covariance import robust_covariance

X = np.linspace(-1.0, 1.0, 10)
CLUSTERS = np.repeat(np.arange(40), 10)  # 40 images of 10 points each
DESIGN = np.column_stack([np.ones(400), np.tile(X, 40)])  # y = a + b x


def _fits(shared_std: float, runs: int = 400, seed: int = 0):
    """Slope and intercept estimates and the covariances reported, over runs."""
    rng = np.random.default_rng(seed)
    estimates, usual, robust = [], [], []
    for _ in range(runs):
        errors = rng.normal(0, 1.0, 400) + np.repeat(rng.normal(0, shared_std, 40), 10)
        p, *_ = np.linalg.lstsq(DESIGN, errors, rcond=None)
        residuals = errors - DESIGN @ p
        sigma = np.sqrt(residuals @ residuals / (400 - 2))
        estimates.append(p)
        usual.append(sigma**2 * np.linalg.inv(DESIGN.T @ DESIGN))
        robust.append(robust_covariance(DESIGN / sigma, residuals / sigma, CLUSTERS))
    return np.array(estimates), np.mean(usual, axis=0), np.mean(robust, axis=0)


def test_agrees_with_the_usual_covariance_for_independent_errors():
    estimates, usual, robust = _fits(0.0)
    assert np.allclose(np.diag(robust), np.diag(usual), rtol=0.15)


def test_covers_errors_an_image_shares():
    estimates, usual, robust = _fits(1.0)
    spread = np.var(estimates, axis=0)
    assert usual[0, 0] < 0.3 * spread[0]  # the usual one is far too small for the intercept
    assert np.allclose(np.diag(robust), spread, rtol=0.25)


def test_prior_rows_enter_by_their_information():
    jacobian = np.vstack([DESIGN, np.diag([10.0, 10.0])])  # a prior of sigma 0.1 on each
    residuals = np.concatenate([np.zeros(400), [3.0, -3.0]])  # its realisation must not count
    clusters = np.concatenate([CLUSTERS, [-1, -1]])
    covariance = robust_covariance(jacobian, residuals, clusters)
    inverse, prior = np.linalg.inv(jacobian.T @ jacobian), jacobian[400:].T @ jacobian[400:]
    assert np.allclose(covariance, inverse @ prior @ inverse)  # the data rows fit exactly


def test_held_covariance_against_monte_carlo():
    """y = a + b x + c x^2 fitted for (a, b) with c held at a value that errs by sigma_c."""
    from core.geometry.covariance import held_covariance

    x = np.linspace(-1.0, 1.0, 50)
    design = np.column_stack([np.ones(50), x])
    sigma_c = 0.3
    rng = np.random.default_rng(1)
    estimates = []
    for _ in range(2000):
        c_error = rng.normal(0, sigma_c)  # the held value is c + c_error; the data have c
        p, *_ = np.linalg.lstsq(design, -c_error * x**2, rcond=None)
        estimates.append(p)
    held = held_covariance(design, [sigma_c * x**2])  # the residuals' change for +1 sigma
    assert np.allclose(np.diag(held), np.var(estimates, axis=0), rtol=0.1)
