"""Peer-side models shared by generate.py (the fixtures) and bench/peers.py (the timings).

statsmodels_models() builds the scalar model x_t = a x_{t-1} + b u_t + w_t, z_t = x_t + v_t
as a statsmodels MLEModel in two initial-state setups; systematic_with() runs
particles.resampling.systematic with a chosen uniform instead of its own draw.
"""

import numpy as np


def statsmodels_models():
    """(PrependedStep, KnownFirstPrediction): MLEModel subclasses built from one case
    dict with keys a, b, mu0, sigma0, u, z; params are (log r, log q)."""
    from statsmodels.tsa.statespace.mlemodel import MLEModel

    class PrependedStep(MLEModel):
        """x_t = a x_{t-1} + b u_t + w_t, z_t = x_t + v_t, with statsmodels' own
        prediction from the known x_0 ~ N(mu0, sigma0^2): the log gets a missing
        observation at t = 0 (statsmodels' loglike skips it, contribution 0) and the
        state intercept c_t = b u_{t+1} carries the control into step t + 1."""

        def __init__(self, c):
            z = np.asarray(c["z"], dtype=float)
            u = np.asarray(c["u"], dtype=float)
            endog = np.concatenate([[np.nan], z])
            super().__init__(
                endog,
                k_states=1,
                initialization="known",
                initial_state=[c["mu0"]],
                initial_state_cov=[[c["sigma0"] ** 2]],
            )
            self["design", 0, 0] = 1.0
            self["transition", 0, 0] = c["a"]
            self["selection", 0, 0] = 1.0
            intercept = np.zeros((1, len(endog)))
            intercept[0, :-1] = c["b"] * u
            self["state_intercept"] = intercept

        @property
        def param_names(self):
            return ["log_r", "log_q"]

        @property
        def start_params(self):
            return np.zeros(2)

        def update(self, params, **kwargs):
            params = super().update(params, **kwargs)
            self["state_cov", 0, 0] = np.exp(params[0])
            self["obs_cov", 0, 0] = np.exp(params[1])

    class KnownFirstPrediction(MLEModel):
        """The same model with statsmodels' initialization at x_1, set by hand in
        update(): a_1 = a mu0 + b u_1, P_1 = a^2 sigma0^2 + r (it depends on r). No
        missing step, so Harvey's analytic score applies."""

        def __init__(self, c):
            z = np.asarray(c["z"], dtype=float)
            self.u = np.asarray(c["u"], dtype=float)
            self.c = c
            super().__init__(z, k_states=1)
            self["design", 0, 0] = 1.0
            self["transition", 0, 0] = c["a"]
            self["selection", 0, 0] = 1.0
            intercept = np.zeros((1, len(z)))
            intercept[0, :-1] = c["b"] * self.u[1:]
            self["state_intercept"] = intercept
            self.ssm.initialize_known(np.zeros(1), np.eye(1))

        @property
        def param_names(self):
            return ["log_r", "log_q"]

        @property
        def start_params(self):
            return np.zeros(2)

        def update(self, params, **kwargs):
            params = super().update(params, **kwargs)
            r = np.exp(params[0])
            self["state_cov", 0, 0] = r
            self["obs_cov", 0, 0] = np.exp(params[1])
            c = self.c
            self.ssm.initialize_known(
                np.array([c["a"] * c["mu0"] + c["b"] * self.u[0]]),
                np.array([[c["a"] ** 2 * c["sigma0"] ** 2 + r]]),
            )

    return PrependedStep, KnownFirstPrediction


class FixedUniform:
    """Stands in for numpy.random inside particles.resampling, so that systematic() runs
    its own code with the offset we choose: its one draw is random.rand(1)."""

    def __init__(self, u):
        self.u = u
        self.calls = 0

    def rand(self, *shape):
        self.calls += 1
        return np.full(shape, self.u)


def systematic_with(rs, W, u):
    """particles.resampling.systematic(W, len(W)) with its uniform replaced by u."""
    saved = rs.random
    stub = FixedUniform(u)
    rs.random = stub
    try:
        A = rs.systematic(np.asarray(W, dtype=float), len(W))
    finally:
        rs.random = saved
    if stub.calls != 1:
        raise SystemExit(f"particles.resampling.systematic drew {stub.calls} uniforms, expected 1")
    return [int(i) for i in A]
