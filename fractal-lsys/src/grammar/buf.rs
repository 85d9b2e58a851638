//! A growable word under construction, whose growth is checked against [`Limits`] before
//! memory is reserved.

use super::Limits;
use crate::error::Error;
use crate::word::{SymbolVec, Word};

/// Symbols, parameter ends and parameters of a word being built (the layout of [`Word`]).
#[derive(Clone, Debug, Default)]
pub(super) struct Buf {
    symbols: SymbolVec,
    ends: Vec<u32>,
    params: Vec<f64>,
    /// Whether `ends` is kept (the system is parametric).
    parametric: bool,
}

fn exceeded(what: &'static str, limit: usize, requested: usize) -> Error {
    Error::LimitExceeded {
        what,
        limit: u64::try_from(limit).unwrap_or(u64::MAX),
        requested: u64::try_from(requested).unwrap_or(u64::MAX),
    }
}

impl Buf {
    /// An empty buffer; `parametric` keeps parameter offsets, `ascii` stores the symbols as
    /// bytes (until one that is not ASCII is pushed).
    pub(super) fn new(parametric: bool, ascii: bool) -> Self {
        Self {
            symbols: SymbolVec::new(ascii),
            parametric,
            ..Self::default()
        }
    }

    /// A buffer holding the modules of `word`.
    pub(super) fn from_word(word: &Word, parametric: bool) -> Self {
        let mut b = Self::new(parametric, word.as_ascii().is_some());
        for m in word.iter() {
            b.push(m.symbol, m.params);
        }
        b
    }

    /// The number of modules.
    #[inline]
    pub(super) fn len(&self) -> usize {
        self.symbols.len()
    }

    /// Removes every module, keeping the memory.
    #[inline]
    pub(super) fn clear(&mut self) {
        self.symbols.clear();
        self.ends.clear();
        self.params.clear();
    }

    /// Module `i`: its symbol and parameters.
    #[inline]
    pub(super) fn get(&self, i: usize) -> Option<(char, &[f64])> {
        let symbol = self.symbols.view().get(i)?;
        if !self.parametric {
            return Some((symbol, &[]));
        }
        let start = if i == 0 {
            0
        } else {
            *self.ends.get(i - 1)? as usize
        };
        let end = *self.ends.get(i)? as usize;
        Some((symbol, self.params.get(start..end)?))
    }

    /// Appends a module (the caller has made room with [`Buf::make_room`] when limits
    /// apply).
    #[inline(always)]
    pub(super) fn push(&mut self, symbol: char, params: &[f64]) {
        self.symbols.push(symbol);
        if self.parametric {
            self.params.extend_from_slice(params);
            self.ends
                .push(u32::try_from(self.params.len()).unwrap_or(u32::MAX));
        }
    }

    /// The bytes of one module's symbol and parameter end.
    #[inline]
    fn module_bytes(&self) -> usize {
        self.symbols.symbol_bytes() + if self.parametric { size_of::<u32>() } else { 0 }
    }

    #[inline]
    fn bytes(&self, modules: usize, params: usize) -> Option<usize> {
        let per_module = self.module_bytes();
        modules
            .checked_mul(per_module)?
            .checked_add(params.checked_mul(size_of::<f64>())?)
    }

    /// Reserves exactly `modules` more modules and `params` more parameters if that stays
    /// within `limits` (a best-effort pre-allocation from an upper bound; nothing happens
    /// otherwise).
    pub(super) fn reserve_bound(&mut self, modules: usize, params: usize, limits: &Limits) {
        let (Some(m), Some(p)) = (
            self.len().checked_add(modules),
            self.params.len().checked_add(params),
        ) else {
            return;
        };
        if m > limits.max_modules || self.bytes(m, p).is_none_or(|b| b > limits.max_bytes) {
            return;
        }
        self.symbols.reserve_exact(modules);
        if self.parametric {
            self.ends.reserve_exact(modules);
            self.params.reserve_exact(params);
        }
    }

    /// Checks that `modules` more modules with `params` more parameters stay within
    /// `limits`, and grows the vectors if needed, geometrically but never past the limits.
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] when they would not; nothing is reserved then.
    pub(super) fn make_room(
        &mut self,
        modules: usize,
        params: usize,
        limits: &Limits,
    ) -> Result<(), Error> {
        let need_m = self.len().saturating_add(modules);
        let need_p = self.params.len().saturating_add(params);
        if need_m > limits.max_modules {
            return Err(exceeded(
                "derived word (modules)",
                limits.max_modules,
                need_m,
            ));
        }
        if need_p > u32::MAX as usize {
            return Err(exceeded(
                "derived word (parameters)",
                u32::MAX as usize,
                need_p,
            ));
        }
        let need_bytes = self.bytes(need_m, need_p).unwrap_or(usize::MAX);
        if need_bytes > limits.max_bytes {
            return Err(exceeded(
                "derived word (bytes)",
                limits.max_bytes,
                need_bytes,
            ));
        }
        if need_m > self.symbols.capacity() {
            let per_module = self.module_bytes();
            let params_bytes = self.params.capacity().saturating_mul(size_of::<f64>());
            let by_bytes = limits.max_bytes.saturating_sub(params_bytes) / per_module;
            let target = self
                .symbols
                .capacity()
                .saturating_mul(2)
                .max(64)
                .min(limits.max_modules)
                .min(by_bytes)
                .max(need_m);
            self.symbols.reserve_exact(target - self.len());
            if self.parametric {
                self.ends.reserve_exact(target - self.ends.len());
            }
        }
        if self.parametric && need_p > self.params.capacity() {
            let module_bytes = self.symbols.capacity().saturating_mul(self.module_bytes());
            let by_bytes = limits.max_bytes.saturating_sub(module_bytes) / size_of::<f64>();
            let target = self
                .params
                .capacity()
                .saturating_mul(2)
                .max(64)
                .min(by_bytes)
                .max(need_p);
            self.params.reserve_exact(target - self.params.len());
        }
        Ok(())
    }

    /// The finished word; parameter offsets are dropped when no module has parameters, so
    /// equal words compare equal however they were built.
    pub(super) fn into_word(self) -> Result<Word, Error> {
        let ends = if self.params.is_empty() {
            Vec::new()
        } else {
            self.ends
        };
        let len = self.symbols.len();
        Word::from_storage(self.symbols, ends, self.params)
            .ok_or_else(|| exceeded("derived word (parameter offsets)", u32::MAX as usize, len))
    }
}
