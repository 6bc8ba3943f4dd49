//! Facts every FMU of this project shares, written once.

/// Date the FMUs' interface was last revised, written as generationDateAndTime so that the
/// generated XML is reproducible (it is committed and checked for drift).
pub const INTERFACE_DATE: &str = "2026-12-12T00:00:00Z";

/// The article's experiments: 0 to 60 s, communicated at the controller's sample time.
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 60.0, 0.002);
