//! The .krf reader and loader must never panic, whatever the bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = candor_kb::read_terms(&text, "<fuzz>");
    let mut kb = candor_kb::Context::new();
    if kb.load_str(&text, "<fuzz>").is_ok() {
        let _ = kb.derive();
    }
});
