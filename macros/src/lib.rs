//! `eqln-macros`: compile-time inclusion of eqln models.
//!
//! ```ignore
//! mod phi1 {
//!     eqln_macros::traj!("models/phi1.json", precision = f32, math = builtin, derivatives);
//! }
//! let motion = phi1::Traj::new(&[0.24]);
//! let [x, y, z] = motion.eval(0.5);
//! ```
//!
//! The macro reads the model at compile time and expands to exactly the tokens `eqln-export
//! --lang rust` prints (the one Rust backend of `eqln-codegen`): `traj`, its derivatives with
//! `derivatives`, `Traj`, the domains and private helpers. Options:
//!
//! | option | meaning |
//! |---|---|
//! | `name = ident` | function name (default `traj`; the struct is its UpperCamelCase) |
//! | `precision = f64` / `f32` | arithmetic precision |
//! | `math = std` / `builtin` | `std` math or built-in sin/cos/exp (for `no_std`) |
//! | `derivatives` | also `traj_dt` and `traj_dt2` |
//! | `clamp` | saturate outputs to the model's workspace bounds |
//!
//! A relative path starts at the calling crate's folder (`CARGO_MANIFEST_DIR`), not at the
//! source file, so that moving a module does not break it. An absolute path is allowed and
//! used as written (a model generated into `OUT_DIR` by a build script, say), though it ties the
//! crate to one machine. The expansion `include_bytes!`s the file, so the crate rebuilds when the
//! model changes. Every problem is a compile error at the path or at the offending option, and a
//! missing file's error names the path it looked at.

#![deny(missing_docs)]

use std::path::{Path, PathBuf};

use eqln_codegen::export::rust_tokens;
use eqln_codegen::macro_input::MacroInput;
use eqln_core::model::Model;
use proc_macro2::{Span, TokenStream};
use quote::quote;
use syn::LitStr;

/// Where relative model paths start; tests of this crate point it at their own folder (the
/// crates `trybuild` builds live elsewhere).
const MANIFEST_DIR_OVERRIDE: &str = "EQLN_MACROS_MANIFEST_DIR";

fn expand(input: MacroInput) -> syn::Result<TokenStream> {
    let MacroInput { path, mut options } = input;
    let relative = path.value();
    let error = |message: String| syn::Error::new(path.span(), message);
    let base = std::env::var_os(MANIFEST_DIR_OVERRIDE)
        .or_else(|| std::env::var_os("CARGO_MANIFEST_DIR"))
        .map(PathBuf::from)
        .ok_or_else(|| error("CARGO_MANIFEST_DIR is not set: build with cargo".into()))?;
    let full = resolve(&base, &relative);
    if !full.exists() {
        return Err(error(format!(
            "model file `{relative}` not found: looked for `{}` ({})",
            full.display(),
            if Path::new(&relative).is_absolute() {
                "an absolute path is used as written"
            } else {
                "a relative path starts at the crate's folder, CARGO_MANIFEST_DIR"
            }
        )));
    }
    let text = eqln_core::input_file::read_capped(&full, eqln_core::model::MAX_FILE_BYTES)
        .map_err(|e| error(format!("cannot read the model file: {e}")))?;
    let model = Model::from_json(&text, relative.as_ref()).map_err(|e| error(e.to_string()))?;
    options.model_name = full
        .file_name()
        .map_or_else(|| relative.clone(), |f| f.to_string_lossy().into_owned());
    let code = rust_tokens(&model, &options).map_err(|e| error(format!("`{relative}`: {e}")))?;
    let tracked = full.to_string_lossy().into_owned();
    let tracked = LitStr::new(&tracked, Span::call_site());
    Ok(quote! {
        // Rebuild when the model changes.
        const _: &[u8] = include_bytes!(#tracked);
        #code
    })
}

/// The file a `traj!` path names: a relative path joined to the crate's folder `base`, an
/// absolute one as written.
fn resolve(base: &Path, written: &str) -> PathBuf {
    let path = Path::new(written);
    if path.is_absolute() {
        path.to_path_buf()
    } else {
        base.join(path)
    }
}

/// Expands to the generated code of an eqln model file: see the crate documentation.
#[proc_macro]
pub fn traj(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    match syn::parse::<MacroInput>(input).and_then(expand) {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

#[cfg(test)]
mod tests {
    use super::resolve;
    use std::path::{Path, PathBuf};

    #[test]
    fn relative_paths_start_at_the_crate_folder() {
        let base = Path::new("/work/robot");
        assert_eq!(
            resolve(base, "models/phi1.json"),
            PathBuf::from("/work/robot/models/phi1.json")
        );
        // `..` is kept, not resolved against the file system: the error names what was tried.
        assert_eq!(
            resolve(base, "../shared/m.json"),
            PathBuf::from("/work/robot/../shared/m.json")
        );
    }

    #[test]
    fn absolute_paths_are_used_as_written() {
        let base = Path::new("/work/robot");
        assert_eq!(
            resolve(base, "/opt/models/m.json"),
            PathBuf::from("/opt/models/m.json")
        );
    }

    #[test]
    fn an_empty_path_names_the_crate_folder() {
        // Reading it then fails as a directory, which the caller reports.
        assert_eq!(resolve(Path::new("/c"), ""), PathBuf::from("/c"));
    }
}
