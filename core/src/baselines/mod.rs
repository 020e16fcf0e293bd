//! Baseline regressors the paper compares TP-EQLN with, on the same splits: so far Gaussian
//! Mixture Regression ([`gmr`]).

pub mod gmr;
