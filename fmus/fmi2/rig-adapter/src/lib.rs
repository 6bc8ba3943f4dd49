//! The RigAdapter FMU: the rig over its serial link, exported through the shared FMI 2.0 layer.

vtol_fmi::export_fmu!(rig_adapter::model::RigAdapter);
