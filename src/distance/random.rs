//! The *random* baseline of §5.4: a fixed random value per state pair.

use super::DistanceFunction;
use crate::world::Scene;

/// A distance that knows nothing about the task: every state pair gets a value drawn once,
/// uniformly from `[0, max)`, by hashing the seed and the pair. The same seed and pair give
/// the same value on every machine and in every run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomDistance {
    seed: u64,
    max: f64,
}

impl RandomDistance {
    /// A random distance with values in `[0, 30)`: 30 is the report's initial exploration σ,
    /// of the order of a few action costs.
    pub fn new(seed: u64) -> Self {
        Self { seed, max: 30.0 }
    }
}

/// FNV-1a: tiny, fast, and, unlike std's `DefaultHasher`, specified, so values are stable
/// across Rust releases.
struct Fnv(u64);

impl Fnv {
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn write_scene(&mut self, scene: &Scene) {
        for object in scene.objects() {
            self.write(&[0xfe]);
            for (attribute, value) in object.features.iter() {
                self.write(attribute.as_bytes());
                self.write(&[0xfd]);
                self.write(value.as_bytes());
                self.write(&[0xfc]);
            }
            self.write(&[object.relation as u8, 0xff]);
        }
    }
}

/// SplitMix64's finaliser: spreads FNV's weak low bits over the whole word.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl DistanceFunction for RandomDistance {
    fn name(&self) -> &str {
        "random"
    }

    fn distance(&self, observed: &Scene, internal: &Scene) -> f64 {
        let mut h = Fnv(0xcbf2_9ce4_8422_2325);
        h.write(&self.seed.to_le_bytes());
        h.write_scene(observed);
        h.write(&[0xaa, 0x55]);
        h.write_scene(internal);
        let unit = (mix(h.0) >> 11) as f64 / (1u64 << 53) as f64;
        unit * self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::catalog::Catalog;

    #[test]
    fn values_are_fixed_per_pair_and_seed_and_in_range() {
        let task = Catalog::builtin().get("trash-paper").expect("in catalog");
        let states = &task.demonstration.scenes();
        let d = RandomDistance::new(7);
        let first = d.distance(&states[0], &states[1]);
        assert_eq!(first.to_bits(), RandomDistance::new(7).distance(&states[0], &states[1]).to_bits());
        assert_ne!(first.to_bits(), RandomDistance::new(8).distance(&states[0], &states[1]).to_bits());
        assert_ne!(first.to_bits(), d.distance(&states[1], &states[0]).to_bits());
        for a in states {
            for b in states {
                let v = d.distance(a, b);
                assert!((0.0..30.0).contains(&v), "{v}");
            }
        }
    }
}
