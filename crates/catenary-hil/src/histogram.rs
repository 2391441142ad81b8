//! Fixed-bin latency histogram, allocated once: percentiles of per-period times without
//! allocating or storing every sample in the loop.

use serde::Serialize;

/// 1 us bins up to `BINS` us; longer samples land in the last bin and in `max`.
const BINS: usize = 100_000;

#[derive(Clone, Debug)]
pub struct Histogram {
    counts: Vec<u32>,
    samples: u64,
    max_ns: u64,
    sum_ns: u128,
}

/// Percentiles of a histogram (us; resolution 1 us, max exact).
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct Percentiles {
    pub p50_us: f64,
    pub p99_us: f64,
    pub p999_us: f64,
    pub max_us: f64,
    pub mean_us: f64,
}

impl Default for Histogram {
    fn default() -> Self {
        Self::new()
    }
}

impl Histogram {
    pub fn new() -> Self {
        Histogram { counts: vec![0; BINS], samples: 0, max_ns: 0, sum_ns: 0 }
    }

    #[inline]
    pub fn record(&mut self, ns: u64) {
        let bin = ((ns / 1000) as usize).min(BINS - 1);
        self.counts[bin] = self.counts[bin].saturating_add(1);
        self.samples += 1;
        self.max_ns = self.max_ns.max(ns);
        self.sum_ns += ns as u128;
    }

    pub fn samples(&self) -> u64 {
        self.samples
    }

    fn quantile_us(&self, q: f64) -> f64 {
        if self.samples == 0 {
            return 0.0;
        }
        let rank = ((q * self.samples as f64).ceil() as u64).max(1);
        let mut seen = 0u64;
        for (bin, &c) in self.counts.iter().enumerate() {
            seen += c as u64;
            if seen >= rank {
                // The bin's upper edge, capped by the exact maximum.
                return ((bin + 1) as f64).min(self.max_ns as f64 / 1000.0);
            }
        }
        self.max_ns as f64 / 1000.0
    }

    pub fn percentiles(&self) -> Percentiles {
        Percentiles {
            p50_us: self.quantile_us(0.5),
            p99_us: self.quantile_us(0.99),
            p999_us: self.quantile_us(0.999),
            max_us: self.max_ns as f64 / 1000.0,
            mean_us: if self.samples > 0 { self.sum_ns as f64 / self.samples as f64 / 1000.0 } else { 0.0 },
        }
    }
}
