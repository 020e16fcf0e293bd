//! Baseline regressors the paper compares TP-EQLN with, on the same splits: Gaussian Mixture
//! Regression ([`gmr`]), Gaussian-process regression ([`gp`]) and a plain tanh MLP trained by
//! eqln's own trainer ([`mlp`]).

pub mod cnmp;
pub mod gmr;
pub mod gp;
pub mod mlp;
pub mod tpgmm;
