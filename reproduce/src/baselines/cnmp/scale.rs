//! Standardisation of the CNMP's inputs and outputs by the training data's mean and standard
//! deviation.

/// Mean and standard deviation of one standardised quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Scale {
    pub(super) mean: f64,
    pub(super) std: f64,
}

impl Scale {
    /// The mean and standard deviation of `values`; a standard deviation of 0 where they are
    /// constant (to round-off), which the caller replaces.
    pub(super) fn of(values: impl Iterator<Item = f64> + Clone) -> Scale {
        let n = values.clone().count().max(1) as f64;
        let mean = values.clone().sum::<f64>() / n;
        let var = values.map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        let std = var.sqrt();
        Scale {
            mean,
            std: if std > 1e-12 * mean.abs().max(1.0) {
                std
            } else {
                0.0
            },
        }
    }

    /// Replaces the zero standard deviations of `scales` by their largest one (1 if all are
    /// zero): a constant output (Φ4's x) is then measured in its siblings' units rather than in
    /// units of 1, where its wiggles would cost nothing.
    pub(super) fn fill_constant(scales: &mut [Scale]) {
        let widest = scales.iter().map(|s| s.std).fold(0.0, f64::max);
        let fill = if widest > 0.0 { widest } else { 1.0 };
        for s in scales.iter_mut().filter(|s| s.std == 0.0) {
            s.std = fill;
        }
    }

    pub(super) fn to_unit(self, v: f64) -> f64 {
        (v - self.mean) / self.std
    }
}
