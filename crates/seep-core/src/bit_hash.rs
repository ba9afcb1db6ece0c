//! A stable 64-bit FNV-1a hash of exact bit patterns, for state hashes and checkpoint
//! fingerprints (unlike `std`'s `DefaultHasher`, whose algorithm may change between Rust
//! releases, the same bits give the same hash on every build).

/// FNV-1a over the little-endian bytes of the values fed to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BitHash(u64);

impl Default for BitHash {
    fn default() -> Self {
        BitHash(0xcbf2_9ce4_8422_2325)
    }
}

impl BitHash {
    /// The hash of nothing (FNV-1a's offset basis).
    pub fn new() -> Self {
        Self::default()
    }

    /// Feeds the bytes of `value`, little-endian.
    pub fn u64(&mut self, value: u64) {
        for b in value.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    /// Feeds the exact bits of `value` (so 0.0 and −0.0 differ, and every NaN payload counts).
    pub fn f64(&mut self, value: f64) {
        self.u64(value.to_bits());
    }

    /// The hash so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_published_fnv1a_vectors_and_sees_every_bit() {
        // FNV-1a 64 of the empty input is the offset basis (FNV reference vectors); of the
        // eight bytes 61 00 … 00 (u64 0x61, little-endian) it is 0x6926124a7b1433c4
        // (computed byte by byte from the FNV-1a definition, outside this code).
        assert_eq!(BitHash::new().finish(), 0xcbf2_9ce4_8422_2325);
        let mut h = BitHash::new();
        h.u64(0x61);
        assert_eq!(h.finish(), 0x6926_124a_7b14_33c4);
        let hash = |v: f64| {
            let mut h = BitHash::new();
            h.f64(v);
            h.finish()
        };
        assert_ne!(hash(0.0), hash(-0.0));
        assert_ne!(hash(1.0), hash(f64::from_bits(1.0f64.to_bits() + 1)));
    }
}
