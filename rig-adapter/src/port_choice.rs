//! Which serial device to open when the `port` parameter is left at its default: masters that
//! cannot set a String parameter before initialisation (OMSimulator's SSP bindings, see the
//! README) still choose the port through `RIG_ADAPTER_PORT`, and a single Arduino Uno on USB
//! is found by its USB identity. Every choice is logged with where it came from.

/// The environment variable that names the port when `port` is left at its default.
pub const PORT_ENV: &str = "RIG_ADAPTER_PORT";

/// USB vendor and product ids of the boards the firmware runs on: Arduino Uno R3 (ATmega16U2
/// bridge, Arduino LLC and Arduino SRL ids) and the original Uno (8U2).
pub const UNO_IDS: [(u16, u16); 3] = [(0x2341, 0x0043), (0x2A03, 0x0043), (0x2341, 0x0001)];

/// A serial port candidate: its path and, for USB ports, vendor, product and serial number.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Device path.
    pub path: String,
    /// USB (vendor, product) ids.
    pub usb: Option<(u16, u16)>,
    /// USB serial number.
    pub serial: Option<String>,
}

/// The port to open and why: the parameter if set, else the environment variable, else the
/// only Uno on USB, else the default (whose open error then lists the ports and hints).
/// `ports` lists the machine's ports; it is called only when the USB identity decides.
pub fn choose(
    param: &str,
    default: &str,
    env: Option<String>,
    ports: impl FnOnce() -> Vec<Candidate>,
) -> (String, String) {
    if param != default {
        return (param.to_string(), "the port parameter".into());
    }
    if let Some(p) = env.filter(|p| !p.trim().is_empty()) {
        return (p, format!("the environment variable {PORT_ENV}"));
    }
    let ports = ports();
    let unos: Vec<&Candidate> = ports.iter().filter(|c| c.usb.is_some_and(|id| UNO_IDS.contains(&id))).collect();
    if let [uno] = unos.as_slice() {
        if uno.path != default {
            let (v, p) = uno.usb.unwrap_or_default();
            return (
                uno.path.clone(),
                format!(
                    "its USB identity (Arduino Uno, VID {v:04x} PID {p:04x}, serial {})",
                    uno.serial.as_deref().unwrap_or("?")
                ),
            );
        }
    }
    let why = match unos.len() {
        0 => "the port parameter's default".to_string(),
        1 => "the port parameter's default (the only Arduino Uno on USB)".to_string(),
        n => format!("the port parameter's default ({n} Arduino Unos on USB: set port or {PORT_ENV} to choose)"),
    };
    (default.to_string(), why)
}

/// The serial ports of this machine (none where the system cannot list them).
pub fn system_ports() -> Vec<Candidate> {
    // serialport's sysfs scan panics where /sys/class/tty is missing (some containers).
    if cfg!(target_os = "linux") && !std::path::Path::new("/sys/class/tty").is_dir() {
        return Vec::new();
    }
    serialport::available_ports()
        .map(|v| {
            v.into_iter()
                .map(|p| {
                    let (usb, serial) = match p.port_type {
                        serialport::SerialPortType::UsbPort(u) => (Some((u.vid, u.pid)), u.serial_number),
                        _ => (None, None),
                    };
                    Candidate { path: p.port_name, usb, serial }
                })
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEFAULT: &str = "/dev/ttyACM0";

    fn uno(path: &str) -> Candidate {
        Candidate { path: path.into(), usb: Some((0x2341, 0x0043)), serial: Some("85736323".into()) }
    }

    #[test]
    fn the_parameter_wins_then_the_environment_then_the_usb_identity() {
        let ports = [uno("/dev/ttyACM3"), Candidate { path: "/dev/ttyS0".into(), usb: None, serial: None }];
        assert_eq!(choose("/dev/rig", DEFAULT, Some("/dev/env".into()), || ports.to_vec()).0, "/dev/rig");
        let (p, why) = choose(DEFAULT, DEFAULT, Some("/dev/env".into()), || ports.to_vec());
        assert_eq!((p.as_str(), why.as_str()), ("/dev/env", "the environment variable RIG_ADAPTER_PORT"));
        let (p, why) = choose(DEFAULT, DEFAULT, None, || ports.to_vec());
        assert_eq!(p, "/dev/ttyACM3");
        assert!(why.contains("USB identity") && why.contains("2341") && why.contains("85736323"), "{why}");
        // An empty variable is not a choice.
        assert_eq!(choose(DEFAULT, DEFAULT, Some(" ".into()), || ports.to_vec()).0, "/dev/ttyACM3");
    }

    #[test]
    fn two_unos_or_none_leave_the_default_and_say_why() {
        let (p, why) = choose(DEFAULT, DEFAULT, None, || vec![uno("/dev/ttyACM1"), uno("/dev/ttyACM2")]);
        assert_eq!(p, DEFAULT);
        assert!(why.contains("2 Arduino Unos"), "{why}");
        let other = Candidate { path: "/dev/ttyUSB0".into(), usb: Some((0x0403, 0x6001)), serial: None };
        assert_eq!(
            choose(DEFAULT, DEFAULT, None, || vec![other]),
            (DEFAULT.into(), "the port parameter's default".into())
        );
    }
}
