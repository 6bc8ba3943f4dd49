//! The hardware side of the project (RIG.md): protocol v1, the serial link, the RigAdapter
//! model behind its FMU, and the rig emulator.

pub mod emulator;
pub mod exit_guard;
pub mod extension;
mod fmu;
pub mod host_line;
pub mod link;
pub mod model;
pub mod params;
pub mod port_choice;
pub mod protocol;
