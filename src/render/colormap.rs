//! Perceptual colour maps for scalar fields on the map.

/// An RGBA colour, 8 bits per channel, not premultiplied.
pub type Rgba = [u8; 4];

/// Anchors of matplotlib's *viridis* (van der Walt & Smith, 2015) at 0, 0.1, …, 1: perceptually
/// uniform and readable in grey and by colour-blind viewers.
const VIRIDIS: [[u8; 3]; 11] = [
    [68, 1, 84],
    [72, 40, 120],
    [62, 74, 137],
    [49, 104, 142],
    [38, 130, 142],
    [31, 158, 137],
    [53, 183, 121],
    [109, 205, 89],
    [180, 222, 44],
    [216, 226, 25],
    [253, 231, 37],
];

/// The viridis colour of `t` in `[0, 1]` (clamped; NaN maps to 0).
pub fn viridis(t: f64) -> Rgba {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let scaled = t * (VIRIDIS.len() - 1) as f64;
    let index = (scaled.floor() as usize).min(VIRIDIS.len() - 2);
    let frac = scaled - index as f64;
    let [a, b] = [VIRIDIS[index], VIRIDIS[index + 1]];
    let mix =
        |i: usize| (f64::from(a[i]) + (f64::from(b[i]) - f64::from(a[i])) * frac).round() as u8;
    [mix(0), mix(1), mix(2), 255]
}

/// How values are mapped to `[0, 1]` before colouring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Scale {
    /// `(v − min) / (max − min)`.
    #[default]
    Linear,
    /// `(ln v − ln min) / (ln max − ln min)` over the positive values: shows the faint trails
    /// that a linear scale hides next to the strong ones.
    Log,
}

/// The value range of a field and the scale to show it with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueRange {
    /// Smallest value shown (positive for [`Scale::Log`]).
    pub min: f64,
    /// Largest value shown.
    pub max: f64,
    /// Linear or logarithmic.
    pub scale: Scale,
}

impl ValueRange {
    /// The range of the finite values of `values` (positive values only for a log scale), or
    /// `None` when there is none.
    pub fn of(values: impl IntoIterator<Item = f64>, scale: Scale) -> Option<Self> {
        let mut min = f64::INFINITY;
        let mut max = f64::NEG_INFINITY;
        for v in values {
            if v.is_finite() && (scale == Scale::Linear || v > 0.0) {
                min = min.min(v);
                max = max.max(v);
            }
        }
        (min <= max).then_some(Self { min, max, scale })
    }

    /// The smallest range holding both (the scale is `self`'s).
    pub fn union(&self, other: &Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
            scale: self.scale,
        }
    }

    /// Where `value` falls in the range, in `[0, 1]`.
    pub fn normalise(&self, value: f64) -> f64 {
        self.normaliser()(value)
    }

    /// [`ValueRange::normalise`] with the range's ends (their logarithms) worked out once, for
    /// colouring millions of cells.
    pub fn normaliser(&self) -> impl Fn(f64) -> f64 + use<> {
        let (scale, min) = (self.scale, self.min);
        let (lo, hi) = match scale {
            Scale::Linear => (self.min, self.max),
            Scale::Log => (self.min.ln(), self.max.ln()),
        };
        move |value| {
            let v = match scale {
                Scale::Linear => value,
                Scale::Log => value.max(min).ln(),
            };
            if hi > lo {
                ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
            } else {
                0.5
            }
        }
    }

    /// The value at position `t` in `[0, 1]` of the range (for legend ticks).
    pub fn value_at(&self, t: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.min + (self.max - self.min) * t,
            Scale::Log => (self.min.ln() + (self.max.ln() - self.min.ln()) * t).exp(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_clamps() {
        assert_eq!(viridis(0.0), [68, 1, 84, 255]);
        assert_eq!(viridis(1.0), [253, 231, 37, 255]);
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }

    #[test]
    fn log_range_spreads_small_values() {
        let range = ValueRange::of([0.01, 1.0, 100.0], Scale::Log).unwrap();
        assert!((range.normalise(1.0) - 0.5).abs() < 1e-12);
        assert!((range.value_at(0.5) - 1.0).abs() < 1e-9);
        let linear = ValueRange::of([0.0, 10.0], Scale::Linear).unwrap();
        assert!((linear.normalise(2.5) - 0.25).abs() < 1e-12);
        assert!(ValueRange::of([f64::NAN], Scale::Linear).is_none());
    }
}
