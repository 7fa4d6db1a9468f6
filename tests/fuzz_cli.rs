//! A handful of arbitrary flag values through the real binary (the in-process fuzz tests in
//! `fuzz_parsers.rs` cover the parsers themselves): every one is a clear error or a solve,
//! never a panic.

use std::process::Command;

use proptest::prelude::*;

const INSTANCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        "[-+0-9.e/=a-z]{0,12}",
        Just("1e20".to_owned()),
        Just("18446744073709551616".to_owned()),
        Just("-0".to_owned()),
        Just("NaN".to_owned()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn flag_values(flag in 0..5usize, v in value()) {
        let mut args = vec!["solve".to_owned(), INSTANCE.to_owned(), "-a".into(), "ismarrt".into()];
        let (name, value) = match flag {
            0 => ("--time-limit", v),
            1 => ("--separation", v),
            2 => ("-P", format!("warm_start={v}")),
            3 => ("-P", v),
            _ => ("--seed", v),
        };
        args.push(name.to_owned());
        args.push(value);
        if flag != 0 {
            args.extend(["--time-limit".to_owned(), "50ms".to_owned()]);
        }
        let out = Command::new(env!("CARGO_BIN_EXE_marrt")).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        prop_assert!(out.status.code().is_some_and(|c| c == 0 || c == 1 || c == 2), "{args:?}: {err}");
        prop_assert!(!err.contains("panicked"), "{args:?}: {err}");
        let stdout = String::from_utf8_lossy(&out.stdout);
        prop_assert!(!stdout.contains("internal error"), "{args:?}: {stdout}");
    }
}
