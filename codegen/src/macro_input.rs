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
                    let v = value(input)?;
                    options.precision = match v.to_string().as_str() {
                        "f64" => Precision::F64,
                        "f32" => Precision::F32,
                        other => {
                            return Err(syn::Error::new(
                                v.span(),
                                format!("precision `{other}`: expected f64 or f32"),
                            ))
                        }
                    };
                }
                "math" => {
                    let v = value(input)?;
                    options.math = match v.to_string().as_str() {
                        "std" => MathLib::Std,
                        "builtin" => MathLib::Builtin,
                        other => {
                            return Err(syn::Error::new(
                                v.span(),
                                format!("math `{other}`: expected std or builtin"),
                            ))
                        }
                    };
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
