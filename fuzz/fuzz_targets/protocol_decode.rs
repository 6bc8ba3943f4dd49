//! Any byte stream into the rig protocol's deframer and decoder: no panic, no hang, and
//! every frame that decodes re-encodes to bytes that decode to the same frame.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rig_adapter::protocol::{Deframer, Frame};

fuzz_target!(|data: &[u8]| {
    let mut d = Deframer::default();
    d.push(data, |r| {
        if let Ok(f) = r {
            let wire = f.encode();
            assert_eq!(Frame::decode(&wire[..wire.len() - 1]).as_ref(), Ok(&f));
        }
    });
    let _ = Frame::decode(data);
});
