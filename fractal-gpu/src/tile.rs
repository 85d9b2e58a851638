//! Splitting a dispatch into tiles of whole rows that fit the device's limits.

use crate::Error;

/// Invocations per workgroup along x and y (the kernels' `@workgroup_size(8, 8, 1)`).
pub(crate) const WORKGROUP: u32 = 8;

/// A plan of row tiles: `rows` rows, at most `per_tile` of them per dispatch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Tiles {
    pub(crate) rows: u32,
    pub(crate) per_tile: u32,
}

impl Tiles {
    /// Plans `rows` rows of `columns` invocations, each row writing `row_bytes` bytes, so
    /// that no output buffer exceeds `max_bytes` (the device's storage binding and buffer
    /// limits, or a smaller cap) and no dispatch exceeds the workgroups per dimension.
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] when one row alone is wider than a dispatch or larger than a
    /// buffer may be.
    pub(crate) fn plan(
        rows: u32,
        columns: u32,
        row_bytes: u64,
        max_bytes: u64,
        limits: &wgpu::Limits,
    ) -> Result<Self, Error> {
        let max_groups = limits.max_compute_workgroups_per_dimension;
        let groups_x = columns.div_ceil(WORKGROUP);
        if groups_x > max_groups {
            return Err(Error::LimitExceeded {
                what: "workgroups along a row",
                requested: u64::from(groups_x),
                limit: u64::from(max_groups),
            });
        }
        let max_bytes = max_bytes
            .min(limits.max_storage_buffer_binding_size)
            .min(limits.max_buffer_size);
        if row_bytes > max_bytes {
            return Err(Error::LimitExceeded {
                what: "bytes of one output row",
                requested: row_bytes,
                limit: max_bytes,
            });
        }
        let by_bytes = u32::try_from(max_bytes / row_bytes.max(1)).unwrap_or(u32::MAX);
        let by_groups = max_groups.saturating_mul(WORKGROUP);
        let per_tile = rows.min(by_bytes).min(by_groups).max(1);
        Ok(Self { rows, per_tile })
    }

    /// The tiles as `(first row, rows)`.
    pub(crate) fn iter(self) -> impl Iterator<Item = (u32, u32)> {
        (0..self.rows)
            .step_by(self.per_tile as usize)
            .map(move |start| (start, self.per_tile.min(self.rows - start)))
    }

    /// The workgroups of a dispatch of `columns × rows` invocations.
    pub(crate) fn groups(columns: u32, rows: u32) -> (u32, u32) {
        (columns.div_ceil(WORKGROUP), rows.div_ceil(WORKGROUP))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cover_every_row_once_within_the_byte_limit() {
        let limits = wgpu::Limits::default();
        let t = Tiles::plan(1000, 640, 640 * 40, 640 * 40 * 7, &limits).expect("fits");
        assert_eq!(t.per_tile, 7);
        let tiles: Vec<_> = t.iter().collect();
        assert_eq!(tiles.first(), Some(&(0, 7)));
        assert_eq!(tiles.last(), Some(&(994, 6)));
        assert_eq!(tiles.iter().map(|t| t.1).sum::<u32>(), 1000);
        assert!(tiles.windows(2).all(|w| w[0].0 + w[0].1 == w[1].0));
    }

    #[test]
    fn a_row_too_large_or_too_wide_is_an_error() {
        let limits = wgpu::Limits::default();
        assert!(matches!(
            Tiles::plan(10, 10, 100, 99, &limits),
            Err(Error::LimitExceeded {
                requested: 100,
                limit: 99,
                ..
            })
        ));
        let wide = limits.max_compute_workgroups_per_dimension * WORKGROUP + 1;
        assert!(matches!(
            Tiles::plan(1, wide, 4, u64::MAX, &limits),
            Err(Error::LimitExceeded {
                what: "workgroups along a row",
                ..
            })
        ));
    }

    #[test]
    fn the_dispatch_limit_bounds_the_rows_of_a_tile() {
        let limits = wgpu::Limits {
            max_compute_workgroups_per_dimension: 4,
            ..Default::default()
        };
        let t = Tiles::plan(100, 16, 4, u64::MAX, &limits).expect("fits");
        assert_eq!(t.per_tile, 32);
        assert_eq!(Tiles::groups(16, 32), (2, 4));
    }
}
