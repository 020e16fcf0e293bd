//! Parsing the input of `eqln_macros::traj!` (here, in an ordinary library, so that it can be
//! tested and fuzzed; the proc-macro crate only calls it).

use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Token};

use crate::export::{ExportOptions, Lang};
use crate::options::{MathLib, Precision};

/// `"path", option, option = value, …`: the input of `eqln_macros::traj!`.
pub struct MacroInput {
    /// The model path as written.
    pub path: LitStr,
    /// What the options ask for (`lang` is Rust).
    pub options: ExportOptions,
}

impl Parse for MacroInput {
    fn parse(input: ParseStream<'_>) -> syn::Result<MacroInput> {
        let path: LitStr = input.parse()?;
        let mut options = ExportOptions::new(Lang::Rust);
        let mut seen: Vec<String> = Vec::new();
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key: Ident = input.parse()?;
            let name = key.to_string();
            if seen.contains(&name) {
                return Err(syn::Error::new(
                    key.span(),
                    format!("option `{name}` is given twice"),
                ));
            }
            seen.push(name.clone());
            let value = |input: ParseStream<'_>| -> syn::Result<Ident> {
                input.parse::<Token![=]>()?;
                input.parse()
            };
            match name.as_str() {
                "name" => options.name = value(input)?.to_string(),
                "precision" => {
                    let choices = [("f64", Precision::F64), ("f32", Precision::F32)];
                    options.precision = choice("precision", &value(input)?, &choices)?;
                }
                "math" => {
                    let choices = [("std", MathLib::Std), ("builtin", MathLib::Builtin)];
                    options.math = choice("math", &value(input)?, &choices)?;
                }
                "derivatives" => options.derivatives = true,
                "clamp" => options.clamp = true,
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown option `{other}`: expected name, precision, math, derivatives or clamp"
                        ),
                    ))
                }
            }
        }
        Ok(MacroInput { path, options })
    }
}

/// The value `v` names among `choices`, or an error at `v` that lists them.
fn choice<T: Copy>(option: &str, v: &Ident, choices: &[(&str, T)]) -> syn::Result<T> {
    let text = v.to_string();
    match choices.iter().find(|(name, _)| *name == text) {
        Some((_, value)) => Ok(*value),
        None => {
            let names: Vec<&str> = choices.iter().map(|c| c.0).collect();
            Err(syn::Error::new(
                v.span(),
                format!("{option} `{text}`: expected {}", names.join(" or ")),
            ))
        }
    }
}
