//! Every error of `traj!` is a compile error at the path or at the option, with a message that
//! says what is wrong (snapshots in `tests/ui/*.stderr`; `TRYBUILD=overwrite` rewrites them).

#[test]
fn errors_are_compile_errors_at_the_right_place() {
    // The crates trybuild builds live under target/; model paths in the cases are relative to
    // this crate's folder.
    std::env::set_var("EQLN_MACROS_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR"));
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
