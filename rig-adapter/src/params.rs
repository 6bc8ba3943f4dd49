//! Parameters of the RigAdapter FMU (RIG.md, "Variables").

vtol_fmi::fmi_enum! {
    /// How u maps to the two ESC pulses.
    pub enum EscMode: "EscMode" {
        /// Two unidirectional ESCs on opposing thrusters: u > 0 drives A, u < 0 drives B.
        #[default]
        Split = "split": "two unidirectional ESCs: u > 0 drives A, u < 0 drives B",
        /// Two 3D ESCs, mirrored: A = N + k u, B = N - k u.
        Bidirectional = "bidirectional": "two 3D ESCs mirrored: A = N + k u, B = N - k u",
        /// Split with an idle bias on both motors.
        Differential = "differential": "split with an idle bias on both motors",
    }
}

/// Every parameter of the adapter.
#[derive(Debug, Clone, PartialEq)]
pub struct RigParams {
    /// Serial device path.
    pub port: String,
    /// Baud rate.
    pub baud: i32,
    /// Handshake timeout, s (covers the DTR reset and the bootloader).
    pub hello_timeout: f64,
    /// No valid telemetry for this long is a fault, s.
    pub comm_timeout: f64,
    /// Requested rig watchdog, ms.
    pub rig_watchdog_ms: i32,
    /// Requested telemetry period, us.
    pub telemetry_period_us: i32,
    /// Expected encoder counts per revolution (0 = take the rig's).
    pub encoder_cpr: i32,
    /// Capture the zero at initialisation (true) or use theta_offset only.
    pub zero_capture: bool,
    /// Angle offset subtracted after the sign, rad.
    pub theta_offset: f64,
    /// +1 or -1: the sign convention of the plant model.
    pub theta_sign: f64,
    /// Input clamp, V.
    pub v_max: f64,
    /// Voltage-to-pulse mapping.
    pub esc_mode: EscMode,
    /// Pulse range and special pulses, us.
    pub pulse_min_us: f64,
    /// Highest pulse, us.
    pub pulse_max_us: f64,
    /// Neutral pulse of 3D ESCs, us.
    pub pulse_neutral_us: f64,
    /// Idle pulse of unidirectional ESCs (motor stopped), us.
    pub pulse_idle_us: f64,
    /// |u| below this gives the off pulse, V.
    pub deadband_v: f64,
    /// Host-side angle trip, rad.
    pub theta_limit: f64,
    /// Pace steps to the wall clock.
    pub realtime: bool,
    /// Simulated seconds per wall second.
    pub realtime_factor: f64,
    /// Lateness beyond which the motors stop, s.
    pub max_lateness: f64,
    /// Low-pass time constant of the rate estimates, s.
    pub velocity_filter_tau: f64,
    /// Arm the motors at initialisation.
    pub auto_arm: bool,
    /// ESC arming time waited after ARMED, s.
    pub arm_delay: f64,
    /// Consecutive bad frames before a fault.
    pub max_consecutive_bad: i32,
}

impl Default for RigParams {
    fn default() -> Self {
        RigParams {
            port: "/dev/ttyACM0".into(),
            baud: 250_000,
            hello_timeout: 3.0,
            comm_timeout: 0.1,
            rig_watchdog_ms: 100,
            telemetry_period_us: 2000,
            encoder_cpr: 0,
            zero_capture: true,
            theta_offset: 0.0,
            theta_sign: 1.0,
            v_max: 12.0,
            esc_mode: EscMode::Split,
            pulse_min_us: 1000.0,
            pulse_max_us: 2000.0,
            pulse_neutral_us: 1500.0,
            pulse_idle_us: 1000.0,
            deadband_v: 0.05,
            theta_limit: 1.4,
            realtime: true,
            realtime_factor: 1.0,
            max_lateness: 0.02,
            velocity_filter_tau: 0.005,
            auto_arm: true,
            arm_delay: 3.0,
            max_consecutive_bad: 10,
        }
    }
}

impl RigParams {
    /// The pulse that stops the motors in this mode.
    pub fn off_pulse(&self) -> f64 {
        match self.esc_mode {
            EscMode::Bidirectional => self.pulse_neutral_us,
            EscMode::Split | EscMode::Differential => self.pulse_idle_us,
        }
    }

    /// Pulses (A, B) for a clamped voltage u (linear: pulse = base + |u|/V_max * span).
    pub fn pulses(&self, u: f64) -> (u16, u16) {
        let off = self.off_pulse();
        let (a, b) = if u.abs() < self.deadband_v {
            (off, off)
        } else {
            let frac = (u.abs() / self.v_max).min(1.0);
            match self.esc_mode {
                EscMode::Bidirectional => {
                    let span = (self.pulse_max_us - self.pulse_neutral_us) * frac * u.signum();
                    (self.pulse_neutral_us + span, self.pulse_neutral_us - span)
                }
                EscMode::Split | EscMode::Differential => {
                    let base = if self.esc_mode == EscMode::Differential { self.pulse_idle_us + 50.0 } else { off };
                    let on = base + (self.pulse_max_us - base) * frac;
                    if u > 0.0 {
                        (on, base)
                    } else {
                        (base, on)
                    }
                }
            }
        };
        let clamp = |p: f64| p.clamp(self.pulse_min_us, self.pulse_max_us).round() as u16;
        (clamp(a), clamp(b))
    }

    /// The voltage a pair of pulses stands for (the inverse of `pulses` in split mode).
    pub fn voltage(&self, a: u16, b: u16) -> f64 {
        let span = self.pulse_max_us - self.off_pulse();
        match self.esc_mode {
            EscMode::Bidirectional => {
                (f64::from(a) - self.pulse_neutral_us) / (self.pulse_max_us - self.pulse_neutral_us) * self.v_max
            }
            _ => (f64::from(a) - f64::from(b)) / span * self.v_max,
        }
    }

    /// Checks values the bounds cannot; errors name the parameter.
    pub fn validate(&self) -> Result<(), String> {
        if self.port.is_empty() {
            return Err("parameter port is empty".into());
        }
        for (n, v) in [
            ("hello_timeout", self.hello_timeout),
            ("comm_timeout", self.comm_timeout),
            ("V_max", self.v_max),
            ("realtime_factor", self.realtime_factor),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(format!("parameter {n} = {v} must be > 0"));
            }
        }
        if self.theta_sign != 1.0 && self.theta_sign != -1.0 {
            return Err(format!("parameter theta_sign = {} must be +1 or -1", self.theta_sign));
        }
        if self.pulse_min_us.is_nan() || self.pulse_min_us >= self.pulse_max_us {
            return Err("parameters pulse_min_us < pulse_max_us required".into());
        }
        Ok(())
    }
}
