//! The contact wire's height deviation along the line, compiled from `[catenary.irregularity]`
//! into a uniform table (docs/theory.md section 1, irregularities): a profile's points resampled,
//! or a spectrum's cosines summed once. It adds to the static height wherever the pantograph meets
//! the wire (the contact gap, the heights and rates observed); it is geometry, not a load.
//!
//! Between table points the deviation is a Catmull-Rom cubic (C1; its slope and curvature give
//! the rates along the path). A profile is zero outside its points. A spectrum's profile is
//! periodic with [`SPECTRUM_PERIOD`] (its frequencies are whole multiples of 1 / period): runs
//! longer than that (a HiL session, a co-simulation past the scenario's duration) repeat it
//! rather than lose it, and the table never holds more than one period.

use crate::scenario::{Irregularity, Spectrum};
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;

/// Points per shortest wavelength of a spectrum's table.
const POINTS_PER_WAVELENGTH: f64 = 16.0;
/// Largest table (points): 8e7 bytes.
const MAX_POINTS: usize = 10_000_000;
/// Period of a generated profile (m): 20 km, far beyond the windows contact-force statistics are
/// taken over, and short enough to sample in a fraction of a second.
pub const SPECTRUM_PERIOD: f64 = 20_000.0;
/// Points between exact evaluations of a cosine's rotation recurrence (its round-off stays ~1e-13).
const RECURRENCE_RESTART: usize = 1024;

/// A height-deviation table on a uniform grid.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightDeviation {
    /// Line position of the first point (m), the spacing (m), the deviations (m), (n_points).
    start: f64,
    spacing: f64,
    values: Vec<f64>,
    /// Periodic with `values.len() * spacing` (a whole period of a generated profile).
    periodic: bool,
}

impl HeightDeviation {
    /// The table of `irregularity` over line positions `range` (m; a spectrum is sampled over it,
    /// a profile keeps its own extent). `None` without a profile or spectrum.
    pub fn compile(irregularity: &Irregularity, range: (f64, f64)) -> Option<Self> {
        match (&irregularity.positions, &irregularity.deviations, &irregularity.spectrum) {
            (Some(x), Some(d), _) => Some(Self::resampled(x, d)),
            (_, _, Some(spectrum)) => Some(Self::synthesised(spectrum, range)),
            _ => None,
        }
    }

    /// A profile's points on a uniform grid at their smallest spacing (no finer than 1 mm, no
    /// more than [`MAX_POINTS`]), linear between them.
    fn resampled(x: &[f64], d: &[f64]) -> Self {
        let (start, end) = (x[0], x[x.len() - 1]);
        let smallest = x.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        let spacing = smallest.max(1e-3).max((end - start) / (MAX_POINTS - 1) as f64);
        // Points on an evenly spaced profile land on its own points (no resampling error).
        let count = ((end - start) / spacing * (1.0 - 1e-9)).ceil() as usize + 1;
        let spacing = (end - start) / (count - 1) as f64;
        let mut k = 0;
        let values = (0..count)
            .map(|i| {
                let xi = start + i as f64 * spacing;
                while k + 2 < x.len() && x[k + 1] < xi {
                    k += 1;
                }
                let t = ((xi - x[k]) / (x[k + 1] - x[k])).clamp(0.0, 1.0);
                d[k] + t * (d[k + 1] - d[k])
            })
            .collect();
        HeightDeviation { start, spacing, values, periodic: false }
    }

    /// `sum_k a_k cos(2 pi f_k x + phi_k)` over `range` (one period if the range is longer):
    /// `harmonics` frequencies f_k at the centres of equal bands between the table's ends,
    /// rounded to whole multiples of 1 / [`SPECTRUM_PERIOD`], `a_k = sqrt(2 S(f_k) df)` so that
    /// the mean square is `sum S df`, phases uniform from a PCG-64 stream seeded with `seed`.
    fn synthesised(spectrum: &Spectrum, range: (f64, f64)) -> Self {
        let (f, s): (Vec<f64>, Vec<f64>) =
            spectrum.wavelengths.iter().map(|l| 1.0 / l).zip(spectrum.densities.iter().copied()).unzip();
        let (f_low, f_high) = (f[0], f[f.len() - 1]);
        let n = spectrum.harmonics;
        let df = (f_high - f_low) / n as f64;
        let mut rng = rand_pcg::Pcg64::seed_from_u64(spectrum.seed);
        let components: Vec<(f64, f64, f64)> = (0..n)
            .map(|k| {
                let fk = f_low + (k as f64 + 0.5) * df;
                let phase = 2.0 * PI * rng.random::<f64>();
                let periodic_f = (fk * SPECTRUM_PERIOD).round().max(1.0) / SPECTRUM_PERIOD;
                ((2.0 * density_at(&f, &s, fk) * df).sqrt(), 2.0 * PI * periodic_f, phase)
            })
            .collect();
        let shortest = spectrum.wavelengths[spectrum.wavelengths.len() - 1];
        let periodic = range.1 - range.0 >= SPECTRUM_PERIOD;
        let (count, spacing) = if periodic {
            // A whole number of points per period.
            let count = (SPECTRUM_PERIOD * POINTS_PER_WAVELENGTH / shortest).ceil() as usize;
            (count, SPECTRUM_PERIOD / count as f64)
        } else {
            let spacing = shortest / POINTS_PER_WAVELENGTH;
            (((range.1 - range.0) / spacing).ceil().max(1.0) as usize + 1, spacing)
        };
        let mut values = vec![0.0; count];
        for &(a, k, phase) in &components {
            add_cosine(&mut values, a, phase + k * range.0, k * spacing);
        }
        HeightDeviation { start: range.0, spacing, values, periodic }
    }

    /// Deviation (m), its slope (1) and curvature (1/m) at line position x; zero outside.
    #[inline]
    pub fn at(&self, x: f64) -> (f64, f64, f64) {
        let n = self.values.len();
        let last = n - 1;
        let mut u = (x - self.start) / self.spacing;
        if self.periodic {
            u = u.rem_euclid(n as f64);
        }
        if !(u >= 0.0 && u <= last as f64 || self.periodic && u.is_finite()) {
            return (0.0, 0.0, 0.0);
        }
        let i = if self.periodic {
            (u.floor() as usize).min(last)
        } else {
            (u.floor() as usize).min(last.saturating_sub(1))
        };
        let t = u - i as f64;
        let p = |j: isize| {
            let k = i as isize + j;
            self.values[if self.periodic { k.rem_euclid(n as isize) } else { k.clamp(0, last as isize) } as usize]
        };
        let (p0, p1, p2, p3) = (p(-1), p(0), p(1), p(2));
        // Catmull-Rom: 0.5 (2 p1 + b t + c t^2 + e t^3).
        let (b, c, e) = (p2 - p0, 2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3, -p0 + 3.0 * p1 - 3.0 * p2 + p3);
        let h = self.spacing;
        (
            0.5 * (2.0 * p1 + t * (b + t * (c + t * e))),
            0.5 * (b + t * (2.0 * c + 3.0 * t * e)) / h,
            0.5 * (2.0 * c + 6.0 * t * e) / (h * h),
        )
    }

    /// The table's line positions (m): first, last; a periodic table repeats beyond them.
    pub fn extent(&self) -> (f64, f64) {
        (self.start, self.start + (self.values.len() - 1) as f64 * self.spacing)
    }
}

/// `values[i] += a cos(phase + i step)`, by rotating `e^(i (phase + i step))` one step at a time
/// (four multiplications a point instead of a cosine), evaluated exactly every
/// [`RECURRENCE_RESTART`] points so that round-off cannot accumulate.
fn add_cosine(values: &mut [f64], a: f64, phase: f64, step: f64) {
    let (sin_step, cos_step) = step.sin_cos();
    for (block, chunk) in values.chunks_mut(RECURRENCE_RESTART).enumerate() {
        let (mut s, mut c) = (phase + (block * RECURRENCE_RESTART) as f64 * step).sin_cos();
        for v in chunk {
            *v += a * c;
            (c, s) = (c * cos_step - s * sin_step, s * cos_step + c * sin_step);
        }
    }
}

/// The tabulated density at spatial frequency `fk` (1/m), linear between the points.
fn density_at(f: &[f64], s: &[f64], fk: f64) -> f64 {
    let j = f.partition_point(|&fj| fj <= fk).clamp(1, f.len() - 1);
    let t = ((fk - f[j - 1]) / (f[j] - f[j - 1])).clamp(0.0, 1.0);
    s[j - 1] + t * (s[j] - s[j - 1])
}
