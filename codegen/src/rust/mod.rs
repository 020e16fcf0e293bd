//! The Rust backend: `pub fn traj(gamma: &[f64; N], t: f64) -> [f64; D]`, its time derivatives,
//! the partially evaluated `Traj` and the model's domains, built as tokens with `quote` (the
//! same tokens a proc-macro expands) and laid out by `prettyplease` alone: the layout is
//! prettyplease's, which `rustfmt` may re-lay out but not otherwise change (tested).
//!
//! [`syntax`] spells statements, [`support`] the helpers and constants; this file assembles the
//! items.

pub mod support;
pub mod syntax;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use crate::backend::{Backend, Exported};
use crate::error::CodegenError;
use crate::escape::rust_doc;
use crate::options::{struct_name, MathLib, Precision, ValidOptions};
use crate::outline::ORDERS;
use crate::runtime::{builtin_sections, needed};
use crate::schedule::{Operand, Plan};
use syntax::RustSyntax;

const BUILTIN_F64: &str = include_str!("../math/builtin_f64.rs");
const BUILTIN_F32: &str = include_str!("../math/builtin_f32.rs");

/// Items and trailing built-in math text of the generated file.
fn items(plan: &Plan, opts: &ValidOptions) -> Result<Parts, CodegenError> {
    let functions = Functions {
        p: RustSyntax::new(opts),
        plan,
        opts,
        strukt: Ident::new(&struct_name(&opts.name), Span::call_site()),
        n: Literal::usize_unsuffixed(plan.params),
        dim: Literal::usize_unsuffixed(plan.outputs()),
    };
    let mut out = functions.direct()?;
    out.extend(functions.partially_evaluated()?);
    let (p, strukt) = (&functions.p, &functions.strukt);
    let consts = support::constants(p, plan, strukt)?;
    let needs = needed(plan, opts.math);
    let helpers = support::helpers(p, &needs);
    let math = match (opts.math, opts.precision) {
        (MathLib::Std, _) => String::new(),
        (MathLib::Builtin, Precision::F64) => {
            builtin_sections(BUILTIN_F64, "// eqln:section", &needs)
        }
        (MathLib::Builtin, Precision::F32) => {
            builtin_sections(BUILTIN_F32, "// eqln:section", &needs)
        }
    };
    Ok(Parts {
        items: out,
        consts,
        helpers,
        math,
    })
}

/// What every output of a function of derivative order `order` passes through: with `clamp`,
/// the function itself saturates at the workspace and its derivatives are finite.
type Wrap<'a> = Option<Box<dyn Fn(usize, TokenStream) -> TokenStream + 'a>>;

fn wrap_for<'a>(opts: &ValidOptions, order: usize, strukt: &'a Ident) -> Wrap<'a> {
    match (opts.clamp, order) {
        (false, _) => None,
        (true, 0) => Some(Box::new(move |i: usize, e: TokenStream| {
            let i = Literal::usize_unsuffixed(i);
            quote!(eqln_saturate(#e, #strukt::WORKSPACE[#i]))
        })),
        (true, _) => Some(Box::new(
            |_: usize, e: TokenStream| quote!(eqln_finite_or_zero(#e)),
        )),
    }
}

/// What the functions and the struct are built from: the syntax, the plan, the options, the
/// struct's name and the array lengths `N` (task parameters) and `D` (outputs).
struct Functions<'a> {
    p: RustSyntax<'a>,
    plan: &'a Plan,
    opts: &'a ValidOptions,
    strukt: Ident,
    n: Literal,
    dim: Literal,
}

impl Functions<'_> {
    /// `traj`, `traj_dt`, `traj_dt2`: each output as a function of `gamma` and `t`.
    fn direct(&self) -> Result<TokenStream, CodegenError> {
        let (p, plan, opts, strukt) = (&self.p, self.plan, self.opts, &self.strukt);
        let (n, dim) = (&self.n, &self.dim);
        let ty = &p.ty;
        let mut out = TokenStream::new();
        for (order, f) in plan.direct.iter().enumerate() {
            let fname = Ident::new(&ORDERS[order].direct(&opts.name), Span::call_site());
            let body = p.body(f, wrap_for(opts, order, strukt).as_deref())?;
            let unused_gamma =
                (!f.reads(|o| matches!(o, Operand::Param(_)))).then(|| quote!(let _ = gamma;));
            let unused_t = (!f.reads(|o| matches!(o, Operand::Time))).then(|| quote!(let _ = t;));
            let doc: Vec<String> = match ORDERS[order].derivative_doc(&format!("[`{}`]", opts.name))
            {
                Some(sentence) => vec![format!(" {sentence}")],
                // The doc lines hold the model's names and file name: untrusted text.
                None => opts
                    .doc
                    .iter()
                    .map(|l| {
                        if l.is_empty() {
                            String::new()
                        } else {
                            format!(" {}", rust_doc(l))
                        }
                    })
                    .collect(),
            };
            out.extend(quote! {
                #(#[doc = #doc])*
                #[inline]
                #[must_use]
                #[allow(clippy::approx_constant)]
                pub fn #fname(gamma: &[#ty; #n], t: #ty) -> [#ty; #dim] {
                    #unused_gamma
                    #unused_t
                    #body
                }
            });
        }
        Ok(out)
    }

    /// The struct that holds what does not depend on time, with `new`, the `eval`s and the
    /// training-domain check.
    fn partially_evaluated(&self) -> Result<TokenStream, CodegenError> {
        let (p, plan, opts, strukt) = (&self.p, self.plan, self.opts, &self.strukt);
        let (n, dim) = (&self.n, &self.dim);
        let ty = &p.ty;
        let k = Literal::usize_unsuffixed(plan.state_len());
        let init_body = {
            let lines = p.statements(&plan.init)?;
            let outs = plan
                .init
                .outputs
                .iter()
                .map(|o| p.operand(o))
                .collect::<Result<Vec<_>, CodegenError>>()?;
            let unused = (!plan.init.reads(|o| matches!(o, Operand::Param(_))))
                .then(|| quote!(let _ = gamma;));
            quote!(#unused #(#lines)* let state = [#(#outs),*]; Self { state })
        };
        let mut methods = Vec::new();
        for (order, f) in plan.staged.iter().enumerate() {
            let m = Ident::new(ORDERS[order].eval, Span::call_site());
            let body = p.body(f, wrap_for(opts, order, strukt).as_deref())?;
            let unused_t = (!f.reads(|o| matches!(o, Operand::Time))).then(|| quote!(let _ = t;));
            let doc = format!(
                " [`{}`] at time `t` for this struct's `gamma`.",
                ORDERS[order].direct(&opts.name)
            );
            methods.push(quote! {
                #[doc = #doc]
                #[inline]
                #[must_use]
                pub fn #m(&self, t: #ty) -> [#ty; #dim] {
                    #unused_t
                    #body
                }
            });
        }
        let struct_doc = [
            format!(
                " [`{}`] partially evaluated on a fixed `gamma`: [`{}::new`] computes every",
                opts.name, strukt
            ),
            " sub-expression that does not depend on time once, so that `eval` computes only"
                .into(),
            " what does (the 1 kHz loop where gamma is fixed for a whole motion).".into(),
        ];
        Ok(quote! {
            #(#[doc = #struct_doc])*
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct #strukt {
                state: [#ty; #k],
            }

            // A learned constant can equal π/2 or e to every printed digit (Φ4's lid turns by
            // π/2): it is a fitted number, not a misspelt `std` constant.
            #[allow(clippy::approx_constant)]
            impl #strukt {
                /// Whether `gamma` lies in the training box (outside it the model extrapolates).
                #[inline]
                #[must_use]
                pub fn in_training_domain(gamma: &[#ty; #n]) -> bool {
                    let mut inside = true;
                    for (g, [lo, hi]) in gamma.iter().zip(Self::TRAINING_BOX) {
                        inside &= (lo..=hi).contains(g);
                    }
                    inside
                }

                /// Computes the time-independent part of every output for `gamma`.
                #[inline]
                #[must_use]
                pub fn new(gamma: &[#ty; #n]) -> Self {
                    #init_body
                }

                #(#methods)*
            }
        })
    }
}

/// The generated file in the order it is written.
struct Parts {
    /// Functions, the struct and its methods.
    items: TokenStream,
    /// The names and domains.
    consts: TokenStream,
    /// Private helpers.
    helpers: TokenStream,
    /// Built-in math, as written in `math/`.
    math: String,
}

/// The file's tokens (also what a proc-macro expands to).
pub fn tokens(plan: &Plan, opts: &ValidOptions) -> Result<TokenStream, CodegenError> {
    let parts = items(plan, opts)?;
    let math: TokenStream = parts
        .math
        .parse()
        .map_err(|e: proc_macro2::LexError| CodegenError::Parse(e.to_string()))?;
    let mut t = parts.items;
    t.extend(parts.consts);
    t.extend(parts.helpers);
    t.extend(math);
    Ok(t)
}

/// The Rust backend: one file for `include!`.
#[derive(Clone, Copy, Debug, Default)]
pub struct RustBackend;

impl Backend for RustBackend {
    fn emit(&self, plan: &Plan, opts: &ValidOptions) -> Result<Exported, CodegenError> {
        Ok(Exported {
            main: source(plan, opts)?,
            header: None,
        })
    }
}

/// The file as Rust source: each part laid out by `prettyplease`, one empty line between
/// parts, and the built-in math appended as written (comments included).
pub fn source(plan: &Plan, opts: &ValidOptions) -> Result<String, CodegenError> {
    let parts = items(plan, opts)?;
    let pretty = |t: TokenStream| -> Result<String, CodegenError> {
        let file: syn::File = syn::parse2(t).map_err(|e| CodegenError::Parse(e.to_string()))?;
        Ok(prettyplease::unparse(&file))
    };
    let mut sections = vec![pretty(parts.items)?, pretty(parts.consts)?];
    sections.push(pretty(parts.helpers)?);
    sections.push(parts.math);
    sections.retain(|s| !s.is_empty());
    Ok(sections.join("\n"))
}
