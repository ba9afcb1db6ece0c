//! Zero-initialised f64 buffers for sparse factors, in transparent huge pages when the kernel
//! gives them.

/// Zero-initialised f64 values in an anonymous memory map advised to the kernel's transparent
/// huge pages (`MADV_HUGEPAGE`; a factor is tens of MB and faer writes all of it once, so 4 kB
/// pages cost one fault each), or on the heap when the map cannot be made.
pub(crate) struct HugePageValues {
    /// The map, when made.
    map: Option<memmap2::MmapMut>,
    /// The values otherwise.
    heap: Vec<f64>,
    /// Number of values.
    len: usize,
}

impl HugePageValues {
    /// `len` zeros.
    pub(crate) fn zeroed(len: usize) -> Self {
        let map = (len > 0).then(|| memmap2::MmapMut::map_anon(len * 8).ok()).flatten();
        // Advice only (Linux): without huge pages the map is still correct.
        #[cfg(target_os = "linux")]
        if let Some(map) = &map {
            let _ = map.advise(memmap2::Advice::HugePage);
        }
        let heap = if map.is_some() { Vec::new() } else { vec![0.0; len] };
        HugePageValues { map, heap, len }
    }

    /// Number of values.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// The values.
    pub(crate) fn as_slice(&self) -> &[f64] {
        match &self.map {
            Some(map) => bytemuck::cast_slice(&map[..self.len * 8]),
            None => &self.heap,
        }
    }

    /// The values, to write.
    pub(crate) fn as_mut_slice(&mut self) -> &mut [f64] {
        match &mut self.map {
            Some(map) => bytemuck::cast_slice_mut(&mut map[..self.len * 8]),
            None => &mut self.heap,
        }
    }
}
