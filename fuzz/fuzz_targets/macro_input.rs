//! The input parser of `eqln_macros::traj!` on arbitrary token streams: an error or options;
//! never a panic.
#![no_main]

use std::str::FromStr;

use eqln_codegen::macro_input::MacroInput;
use libfuzzer_sys::fuzz_target;
use proc_macro2::TokenStream;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(tokens) = TokenStream::from_str(text) else {
        return;
    };
    let _ = syn::parse2::<MacroInput>(tokens);
});
