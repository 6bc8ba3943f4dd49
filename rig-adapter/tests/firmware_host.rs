//! The firmware's protocol code (plain C, shared with the sketch) built for the host and run
//! on the same hand-made golden frames as the Rust codec: both agree byte for byte.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn c_protocol_matches_the_golden_frames() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let fw = dir.join("firmware");
    let exe = std::env::temp_dir().join(format!("rig-host-test-{}", std::process::id()));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let build = Command::new(&cc)
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(&fw)
        .arg(fw.join("host_test.c"))
        .arg(fw.join("rig_firmware/rig_protocol.c"))
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("a C compiler (cc) to build the host test");
    assert!(build.status.success(), "{}", String::from_utf8_lossy(&build.stderr));
    let run = Command::new(&exe).arg(dir.join("tests/golden_frames.txt")).output().expect("run the host test");
    let _ = std::fs::remove_file(&exe);
    let out = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{out}{}", String::from_utf8_lossy(&run.stderr));
    assert_eq!(out.trim(), "12 passed, 0 failed");
}
