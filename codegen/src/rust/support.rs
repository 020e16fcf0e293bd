//! What the Rust functions lean on: the private helpers (`eqln_sigmoid`, `eqln_sech`,
//! `eqln_tanh`, the clamp helpers) and the names and domains as associated constants.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use super::syntax::RustSyntax;
use crate::error::CodegenError;
use crate::escape::rust_string;
use crate::options::{MathLib, Precision};
use crate::runtime::Needs;
use crate::schedule::Plan;

/// The private helpers `needs` calls (and the clamp helpers with `clamp`).
pub fn helpers(p: &RustSyntax<'_>, needs: &Needs) -> TokenStream {
    let ty = &p.ty;
    // A method receiver that is not a single identifier needs parentheses.
    let call_exp = |arg: TokenStream, simple: bool| match (p.opts.math, simple) {
        (MathLib::Std, true) => quote!(#arg.exp()),
        (MathLib::Std, false) => quote!((#arg).exp()),
        (MathLib::Builtin, _) => quote!(eqln_exp(#arg)),
    };
    let mut out = TokenStream::new();
    if needs.sigmoid {
        let a = call_exp(quote!(-z), false);
        let b = call_exp(quote!(z), true);
        out.extend(quote! {
            /// `1 / (1 + e^-z)`, evaluated so that `e^…` never overflows.
            #[inline]
            fn eqln_sigmoid(z: #ty) -> #ty {
                if z >= 0.0 {
                    1.0 / (1.0 + #a)
                } else {
                    let e = #b;
                    e / (1.0 + e)
                }
            }
        });
    }
    let (sign, abs) = match p.opts.precision {
        Precision::F64 => (
            quote!(0x8000_0000_0000_0000_u64),
            quote!(0x7fff_ffff_ffff_ffff_u64),
        ),
        Precision::F32 => (quote!(0x8000_0000_u32), quote!(0x7fff_ffff_u32)),
    };
    if needs.sech {
        // -|z|: with std, `abs`; without, by setting the sign bit (`abs` is not in `core` on
        // every toolchain this code supports).
        let e = match p.opts.math {
            MathLib::Std => quote!((-z.abs()).exp()),
            MathLib::Builtin => quote!(eqln_exp(#ty::from_bits(z.to_bits() | #sign))),
        };
        out.extend(quote! {
            /// `2 / (e^z + e^-z)`, evaluated so that `e^…` never overflows.
            #[inline]
            fn eqln_sech(z: #ty) -> #ty {
                let e = #e;
                2.0 * e / (1.0 + e * e)
            }
        });
    }
    if needs.tanh && p.opts.math == MathLib::Builtin {
        out.extend(quote! {
            /// `tanh z` from one `e^(-2|z|)`.
            #[inline]
            fn eqln_tanh(z: #ty) -> #ty {
                let e = eqln_exp(-(2.0 * #ty::from_bits(z.to_bits() & #abs)));
                let r = (1.0 - e) / (1.0 + e);
                if z < 0.0 {
                    return -r;
                }
                r
            }
        });
    }
    if p.opts.clamp {
        out.extend(quote! {
            /// `y` limited to `[lo, hi]`; NaN becomes the middle of the range.
            #[inline]
            fn eqln_saturate(y: #ty, [lo, hi]: [#ty; 2]) -> #ty {
                if y.is_nan() {
                    return 0.5 * (lo + hi);
                }
                y.max(lo).min(hi)
            }
            /// `y` if finite, else 0.
            #[inline]
            fn eqln_finite_or_zero(y: #ty) -> #ty {
                if !y.is_finite() {
                    return 0.0;
                }
                y
            }
        });
    }
    out
}

/// `[[lo, hi], …]`.
fn rows(p: &RustSyntax<'_>, rows: &[[f64; 2]]) -> Result<TokenStream, CodegenError> {
    let rows = rows
        .iter()
        .map(|[lo, hi]| {
            let (lo, hi) = (p.lit(*lo)?, p.lit(*hi)?);
            Ok(quote!([#lo, #hi]))
        })
        .collect::<Result<Vec<_>, CodegenError>>()?;
    Ok(quote!([#(#rows),*]))
}

/// The names and domains as associated constants of `strukt`.
pub fn constants(
    p: &RustSyntax<'_>,
    plan: &Plan,
    strukt: &Ident,
) -> Result<TokenStream, CodegenError> {
    let d = &p.opts.domains;
    let ty = &p.ty;
    let n = Literal::usize_unsuffixed(plan.params);
    let dim = Literal::usize_unsuffixed(plan.outputs());
    // Names are untrusted text; a string literal token escapes whatever they hold.
    let params = d.params.iter().map(|s| rust_string(s));
    let outputs = d.outputs.iter().map(|s| rust_string(s));
    let training = rows(p, &d.training_box)?;
    let feature = rows(p, &d.feature_box)?;
    let time = {
        let (lo, hi) = (p.lit(d.time[0])?, p.lit(d.time[1])?);
        quote!([#lo, #hi])
    };
    let workspace = match &d.workspace {
        Some(ws) => {
            let ws = rows(p, ws)?;
            quote! {
                /// `[lo, hi]` per output: the workspace bounds of the demonstrations.
                pub const WORKSPACE: [[#ty; 2]; #dim] = #ws;
            }
        }
        None => TokenStream::new(),
    };
    Ok(quote! {
        #[allow(clippy::approx_constant)]
        impl #strukt {
            /// Task parameter names, in `gamma` order.
            pub const PARAMS: [&str; #n] = [#(#params),*];
            /// Output names, in output order.
            pub const OUTPUTS: [&str; #dim] = [#(#outputs),*];
            /// `[lo, hi]` per task parameter: where the training demonstrations lie.
            pub const TRAINING_BOX: [[#ty; 2]; #n] = #training;
            /// `[lo, hi]` per task parameter: the whole feature space of the task.
            pub const FEATURE_BOX: [[#ty; 2]; #n] = #feature;
            /// `[lo, hi]` of time.
            pub const TIME: [#ty; 2] = #time;
            #workspace
        }
    })
}
