"""The LQI tracker of SPEC.md section 3 written as a PythonFMU: the baseline that
`fmu-build bench` steps with the same Rust master as our LqRviController, for the per-step
cost ratio. Same inputs, output and arithmetic as LqRviController with controller = lqi,
derivative_source = inputs and encoder_cpr = 0; the gains come in as parameters (the bench
copies ours). Build: python -m pythonfmu build -f lqi_python.py -d DIR (gives LqiPython.fmu).
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class LqiPython(Fmi2Slave):
    """LQI: eps[k] = eps[k-1] + e T, u = -(k_th th + k_thd thd + k_thdd thdd) - k_eps eps."""

    author = "vtol-fmi"
    description = "LQI pitch tracker (PythonFMU baseline for the benchmarks)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.theta_ref = 0.0
        self.theta = 0.0
        self.thetadot = 0.0
        self.thetaddot = 0.0
        self.e_noise = 0.0
        self.u = 0.0
        self.k_th = 2.5452180829
        self.k_thd = 3.8841158499
        self.k_thdd = 0.2273257286
        self.k_eps = -6.6714894836
        self.T = 0.002
        self.u_max = 24.0
        self.eps = 0.0
        for name in ("theta_ref", "theta", "thetadot", "thetaddot", "e_noise"):
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        self.register_variable(Real("u", causality=Fmi2Causality.output))
        for name in ("k_th", "k_thd", "k_thdd", "k_eps", "T", "u_max"):
            self.register_variable(
                Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))

    def do_step(self, current_time, step_size):
        # One tick per step (the bench steps at h = T); u is the tick at current_time.
        e = self.theta_ref - self.theta + self.e_noise
        self.eps = self.eps + e * self.T
        u_raw = -(self.k_th * self.theta + self.k_thd * self.thetadot + self.k_thdd * self.thetaddot) \
            - self.k_eps * self.eps
        self.u = min(max(u_raw, -self.u_max), self.u_max)
        return True
