//! The fast path for D0L systems (deterministic, context-free, non-parametric; brackets
//! allowed): dense successor tables for ASCII symbols with a map for the others, exact
//! word lengths known (and checked against the limits) before anything is allocated, and a
//! fill made of fixed-width block copies.
//!
//! The length of every word of an n-step derivation comes from the symbol counts: with
//! `c_k[s]` the number of symbols `s` in word k, `c_{k+1}[t] = Σ_s c_k[s] · #t(succ(s))`
//! (ABOP §1.2's growth functions), a product over the alphabet that costs nothing next to
//! the rewriting. So one buffer is sized for the last word and the word the last step
//! rewrites, and the words are rewritten back and forth between its two halves.
//!
//! Besides the successors, the table keeps the successors after `k` steps (`k` up to 8,
//! as long as they stay short: at most 1024 symbols each, 16 384 in all). Word `n` is then
//! word `n − k` rewritten once by that table, so a derivation makes `n mod k` single steps
//! from the axiom and then steps of `k`: fewer passes over the words, longer copies per
//! symbol read (the successors of ABOP's plants are a few symbols long: the one-step
//! table reads a symbol for every two or three it writes), and a buffer of word `n` and
//! word `n − k` instead of word `n − 1`.
//!
//! When the axiom and every successor are ASCII (nearly every grammar), so is every word of
//! the derivation: the tables and the words hold bytes, a quarter of the memory of `char`s,
//! which matters because writing fresh memory (first-touch page faults) is most of the cost
//! of deriving a long word. Otherwise they hold `char`s. The kernel is generic over the two.

use std::collections::HashMap;

use super::Limits;
use super::rules::Rules;
use crate::error::Error;
use crate::word::{SymbolSlice, SymbolVec};

/// The most steps a multi-step table spans.
const MAX_POWER_STEPS: u32 = 8;
/// The longest successor a multi-step table holds.
const MAX_POWER_SUCCESSOR: usize = 1024;
/// The most symbols a multi-step table holds (its 128 ASCII symbols included).
const MAX_POWER_SYMBOLS: usize = 16_384;

/// A symbol type of the kernel: `u8` for ASCII alphabets, `char` for the others.
trait Sym: Copy + Default + Into<char> {
    /// Symbols copied per block. Every successor is copied in blocks of this many symbols
    /// (16 bytes or 32), so the tables and the output carry this much padding and the
    /// copies have a fixed width the compiler turns into one or two vector moves.
    const BLOCK: usize;

    /// The index of the symbol in the ASCII table, if it is ASCII.
    fn ascii(self) -> Option<usize>;

    /// The symbols of `flat` when they are of this type.
    fn of(flat: &Flat) -> Option<&[Self]>;
}

impl Sym for u8 {
    const BLOCK: usize = 16;

    #[inline(always)]
    fn ascii(self) -> Option<usize> {
        // Byte storage only ever holds ASCII (below 128), so the mask changes nothing; it
        // lets the compiler drop the bounds check on the 128-entry table.
        Some(usize::from(self & 0x7f))
    }

    fn of(flat: &Flat) -> Option<&[Self]> {
        match flat {
            Flat::Ascii(f) => Some(f),
            Flat::Chars(_) => None,
        }
    }
}

impl Sym for char {
    const BLOCK: usize = 8;

    #[inline(always)]
    fn ascii(self) -> Option<usize> {
        let code = u32::from(self);
        (code < 128).then_some(code as usize)
    }

    fn of(flat: &Flat) -> Option<&[Self]> {
        match flat {
            Flat::Ascii(_) => None,
            Flat::Chars(f) => Some(f),
        }
    }
}

/// Output symbols that can hold an input symbol `I`: bytes hold bytes, `char`s hold both.
trait Widen<I>: Sym {
    fn widen(i: I) -> Self;
}

impl Widen<Self> for u8 {
    #[inline(always)]
    fn widen(i: Self) -> Self {
        i
    }
}

impl Widen<u8> for char {
    #[inline(always)]
    fn widen(i: u8) -> Self {
        Self::from(i)
    }
}

impl Widen<Self> for char {
    #[inline(always)]
    fn widen(i: Self) -> Self {
        i
    }
}

/// Where a symbol's successor lies in a table's flat symbols.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(super) struct Entry {
    pub(super) start: u32,
    pub(super) len: u32,
    /// Whether the symbol has a production (otherwise the entry is the symbol itself).
    pub(super) rule: bool,
}

/// The symbols of a table: the 128 ASCII symbols, then the successors (then, in the
/// one-step table, the axiom), then a block of padding; bytes when they are all ASCII.
#[derive(Clone, Debug, PartialEq)]
enum Flat {
    Ascii(Vec<u8>),
    Chars(Vec<char>),
}

impl Flat {
    /// `flat` as bytes when it is all ASCII, padded by a block.
    fn new(mut flat: Vec<char>) -> Self {
        if flat.iter().all(char::is_ascii) {
            let mut bytes: Vec<u8> = flat.iter().map(|&c| c as u8).collect();
            bytes.resize(bytes.len() + u8::BLOCK, 0);
            Self::Ascii(bytes)
        } else {
            flat.resize(flat.len() + char::BLOCK, '\0');
            Self::Chars(flat)
        }
    }

    /// Symbol `i` (`'\0'` past the end).
    #[inline]
    fn symbol(&self, i: usize) -> char {
        match self {
            Self::Ascii(f) => f.get(i).map_or('\0', |&b| char::from(b)),
            Self::Chars(f) => f.get(i).copied().unwrap_or('\0'),
        }
    }

    /// The bytes of one symbol and the symbols of padding a buffer needs.
    fn layout(&self) -> Layout {
        match self {
            Self::Ascii(_) => Layout::of::<u8>(),
            Self::Chars(_) => Layout::of::<char>(),
        }
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// A successor table: for every symbol, where what it becomes lies in the flat symbols.
#[derive(Clone, Debug, PartialEq)]
struct Successors {
    /// Entries of the ASCII symbols; symbols without productions point at themselves.
    ascii: [Entry; 128],
    /// Entries of the non-ASCII symbols that have productions.
    other: HashMap<char, Entry>,
    flat: Flat,
}

impl Successors {
    /// The table of `preds[i] → words[i]`, with `extra` stored after the successors (its
    /// entry is returned).
    fn new(preds: &[char], words: &[Vec<char>], extra: &[char]) -> (Self, Entry) {
        let mut flat: Vec<char> = (0u8..128).map(char::from).collect();
        let mut ascii = [Entry::default(); 128];
        for (k, e) in ascii.iter_mut().enumerate() {
            *e = Entry {
                start: to_u32(k),
                len: 1,
                rule: false,
            };
        }
        let mut other = HashMap::new();
        for (&pred, word) in preds.iter().zip(words) {
            let entry = Entry {
                start: to_u32(flat.len()),
                len: to_u32(word.len()),
                rule: true,
            };
            flat.extend_from_slice(word);
            match usize::try_from(u32::from(pred)) {
                Ok(code) if code < 128 => ascii[code] = entry,
                _ => {
                    other.insert(pred, entry);
                }
            }
        }
        let extra_entry = Entry {
            start: to_u32(flat.len()),
            len: to_u32(extra.len()),
            rule: false,
        };
        flat.extend_from_slice(extra);
        let table = Self {
            ascii,
            other,
            flat: Flat::new(flat),
        };
        (table, extra_entry)
    }

    /// The entry of `c`: its successor, or `None` for a non-ASCII symbol without a
    /// production.
    #[inline]
    fn entry(&self, c: char) -> Option<Entry> {
        let code = u32::from(c);
        if code < 128 {
            Some(self.ascii[code as usize])
        } else {
            self.other.get(&c).copied()
        }
    }

    /// The symbols with productions, ASCII ones first, each group in code order.
    fn predecessors(&self) -> Vec<char> {
        let mut preds: Vec<char> = (0u8..128)
            .filter(|&b| self.ascii[usize::from(b)].rule)
            .map(char::from)
            .collect();
        let mut others: Vec<char> = self.other.keys().copied().collect();
        others.sort_unstable();
        preds.extend(others);
        preds
    }

    /// `word` rewritten once, or `None` once it would pass `cap` symbols.
    fn rewrite_chars(&self, word: &[char], cap: usize) -> Option<Vec<char>> {
        let mut out = Vec::new();
        for &c in word {
            match self.entry(c) {
                Some(e) => {
                    let start = e.start as usize;
                    out.extend((start..start + e.len as usize).map(|i| self.flat.symbol(i)));
                }
                None => out.push(c),
            }
            if out.len() > cap {
                return None;
            }
        }
        Some(out)
    }

    /// The table of this one applied `k` times, for the largest `k` of 2 to
    /// [`MAX_POWER_STEPS`] whose successors stay within [`MAX_POWER_SUCCESSOR`] and
    /// [`MAX_POWER_SYMBOLS`]; `None` when already two steps do not.
    fn power(&self) -> Option<(u32, Self)> {
        let preds = self.predecessors();
        let mut words: Vec<Vec<char>> = preds
            .iter()
            .map(|&c| self.rewrite_chars(&[c], MAX_POWER_SUCCESSOR))
            .collect::<Option<_>>()?;
        let mut steps = 1;
        while steps < MAX_POWER_STEPS {
            let Some(next) = words
                .iter()
                .map(|w| self.rewrite_chars(w, MAX_POWER_SUCCESSOR))
                .collect::<Option<Vec<_>>>()
            else {
                break;
            };
            if 128 + next.iter().map(Vec::len).sum::<usize>() > MAX_POWER_SYMBOLS {
                break;
            }
            words = next;
            steps += 1;
        }
        (steps >= 2).then(|| (steps, Self::new(&preds, &words, &[]).0))
    }

    /// The length of the word that rewriting `word` gives.
    fn next_len<I: Sym>(&self, word: &[I]) -> u64 {
        let mut total = 0u64;
        for &c in word {
            total += match c.ascii() {
                Some(k) => u64::from(self.ascii[k].len),
                None => self.other.get(&c.into()).map_or(1, |e| u64::from(e.len)),
            };
        }
        total
    }

    /// Writes the rewriting of `word` to the start of `out`, which must have room for it
    /// and `O::BLOCK` symbols more (the block copies overhang); returns its length. `flat`
    /// is this table's flat symbols (with their padding).
    #[inline]
    fn fill<I: Sym, O: Widen<I>>(&self, flat: &[O], word: &[I], out: &mut [O]) -> usize {
        let mut pos = 0usize;
        for &c in word {
            if let Some(code) = c.ascii() {
                let e = self.ascii[code];
                let (start, len) = (e.start as usize, e.len as usize);
                // Copy whole blocks, at least one (most successors fit one): the padding of
                // `flat` and `out` takes the overhang, and the next successor overwrites it.
                let mut k = 0;
                loop {
                    if let (Some(dst), Some(src)) = (
                        out.get_mut(pos + k..pos + k + O::BLOCK),
                        flat.get(start + k..start + k + O::BLOCK),
                    ) {
                        dst.copy_from_slice(src);
                    }
                    k += O::BLOCK;
                    if k >= len {
                        break;
                    }
                }
                pos += len;
            } else if let Some(e) = self.other.get(&c.into()) {
                let src = symbols_of(flat, *e);
                if let Some(dst) = out.get_mut(pos..pos + src.len()) {
                    dst.copy_from_slice(src);
                }
                pos += src.len();
            } else {
                if let Some(slot) = out.get_mut(pos) {
                    *slot = O::widen(c);
                }
                pos += 1;
            }
        }
        pos
    }
}

/// The successor tables of a D0L system and what its lengths are computed from.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct D0lTable {
    /// The successors (and the axiom after them).
    one: Successors,
    /// The successors after several steps, and how many, when they are short enough.
    power: Option<(u32, Successors)>,
    /// The axiom's place in the one-step table.
    pub(super) axiom: Entry,
    /// Index in `alphabet` of each ASCII symbol that occurs (`u32::MAX` otherwise).
    ascii_index: [u32; 128],
    /// Index of each other symbol that occurs.
    other_index: HashMap<char, u32>,
    /// The number of symbols indexed.
    alphabet: usize,
    /// For each symbol of the alphabet: `None` when it has no production, else its
    /// successor as (symbol index, count) pairs.
    growth: Vec<Option<Vec<(u32, u64)>>>,
    /// The symbol counts of the axiom.
    axiom_counts: Vec<u64>,
}

/// How one derivation uses its buffer: the words it writes (their step numbers and
/// lengths, from the axiom to word n), where the halves split, and the size of the whole.
struct Plan {
    words: Vec<(u32, u64)>,
    half: usize,
    size: usize,
}

impl D0lTable {
    /// The tables of a system whose productions are all deterministic, context-free and
    /// non-parametric.
    pub(super) fn new(rules: &Rules, axiom: SymbolSlice<'_>) -> Self {
        let preds: Vec<char> = rules.productions.iter().map(|p| p.pred).collect();
        let words: Vec<Vec<char>> = rules
            .productions
            .iter()
            .map(|p| p.successor.iter().map(|m| m.symbol).collect())
            .collect();
        let axiom_symbols: Vec<char> = axiom.iter().collect();
        let (one, axiom_entry) = Successors::new(&preds, &words, &axiom_symbols);
        let power = one.power();
        let mut table = Self {
            one,
            power,
            axiom: axiom_entry,
            ascii_index: [u32::MAX; 128],
            other_index: HashMap::new(),
            alphabet: 0,
            growth: Vec::new(),
            axiom_counts: Vec::new(),
        };
        // Number every symbol that can occur: the axiom's and the successors'.
        let mut symbols: Vec<char> = axiom_symbols.clone();
        for p in &rules.productions {
            symbols.push(p.pred);
            symbols.extend(p.successor.iter().map(|m| m.symbol));
        }
        for &c in &symbols {
            table.index_or_insert(c);
        }
        table.growth = vec![None; table.alphabet];
        for p in &rules.productions {
            let mut targets: Vec<u32> = p
                .successor
                .iter()
                .map(|m| table.index_or_insert(m.symbol))
                .collect();
            targets.sort_unstable();
            let mut counts: Vec<(u32, u64)> = Vec::new();
            for t in targets {
                match counts.last_mut() {
                    Some((u, n)) if *u == t => *n += 1,
                    _ => counts.push((t, 1)),
                }
            }
            let s = table.index_or_insert(p.pred) as usize;
            if let Some(slot) = table.growth.get_mut(s) {
                *slot = Some(counts);
            }
        }
        let mut axiom_counts = vec![0u64; table.alphabet];
        for &c in &axiom_symbols {
            if let Some(n) = axiom_counts.get_mut(table.index_or_insert(c) as usize) {
                *n += 1;
            }
        }
        table.axiom_counts = axiom_counts;
        table
    }

    /// The index of `c` in the alphabet, numbering it if it is new.
    fn index_or_insert(&mut self, c: char) -> u32 {
        let next = to_u32(self.alphabet);
        let code = u32::from(c);
        let k = if code < 128 {
            let slot = &mut self.ascii_index[code as usize];
            if *slot == u32::MAX {
                *slot = next;
            }
            *slot
        } else {
            *self.other_index.entry(c).or_insert(next)
        };
        if k == next {
            self.alphabet += 1;
        }
        k
    }

    /// The lengths of words 0 to `n`, from the symbol counts.
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] as soon as a word would have more than
    /// `limits.max_modules` modules (or, alone, more than `limits.max_bytes` bytes).
    fn lengths(&self, n: u32, limits: &Limits) -> Result<Vec<u64>, Error> {
        let layout = self.one.flat.layout();
        let mut counts = self.axiom_counts.clone();
        let mut next = vec![0u64; counts.len()];
        let mut lengths = Vec::with_capacity(n as usize + 1);
        let axiom_len = counts.iter().fold(0u64, |a, &b| a.saturating_add(b));
        check(axiom_len, 0, layout, limits)?;
        lengths.push(axiom_len);
        for _ in 0..n {
            next.iter_mut().for_each(|x| *x = 0);
            for (s, &count) in counts.iter().enumerate() {
                if count == 0 {
                    continue;
                }
                match self.growth.get(s) {
                    Some(Some(successor)) => {
                        for &(t, k) in successor {
                            if let Some(x) = next.get_mut(t as usize) {
                                *x = x.saturating_add(count.saturating_mul(k));
                            }
                        }
                    }
                    _ => {
                        if let Some(x) = next.get_mut(s) {
                            *x = x.saturating_add(count);
                        }
                    }
                }
            }
            core::mem::swap(&mut counts, &mut next);
            let len = counts.iter().fold(0u64, |a, &b| a.saturating_add(b));
            check(len, 0, layout, limits)?;
            lengths.push(len);
        }
        Ok(lengths)
    }

    /// The words an `n`-step derivation writes and the layout of its buffer, checked
    /// against `limits`: the axiom, `n mod k` single steps, then steps of `k` (with a
    /// multi-step table of `k` steps; single steps all the way otherwise).
    fn plan(&self, n: u32, limits: &Limits) -> Result<Plan, Error> {
        let layout = self.one.flat.layout();
        let lengths = self.lengths(n, limits)?;
        let k = match self.power {
            Some((k, _)) if k <= n => k,
            _ => 1,
        };
        let singles = n % k;
        let words: Vec<(u32, u64)> = (0..=singles)
            .chain((1..=(n - singles) / k).map(|j| singles + j * k))
            .map(|step| (step, lengths.get(step as usize).copied().unwrap_or(0)))
            .collect();
        // The last word and every second one before it live at the start of the buffer
        // (so word `n` ends up there), the others after them.
        let mut max_same = 0u64;
        let mut max_other = 0u64;
        for (j, &(_, len)) in words.iter().rev().enumerate() {
            if j.is_multiple_of(2) {
                max_same = max_same.max(len);
            } else {
                max_other = max_other.max(len);
            }
        }
        let second = if words.len() > 1 {
            max_other + layout.block
        } else {
            0
        };
        check(max_same, second, layout, limits)?;
        // `check` bounds both by `max_modules` and `max_bytes`, so they fit a usize.
        let half = usize::try_from(max_same.saturating_add(layout.block)).unwrap_or(usize::MAX);
        let size = half.saturating_add(usize::try_from(second).unwrap_or(usize::MAX));
        Ok(Plan { words, half, size })
    }

    /// Derives word `n` into `buf` (whose memory is reused when it holds symbols of the
    /// tables' kind; its contents are overwritten).
    ///
    /// The lengths of all words are computed first and checked against `limits`; then
    /// `buf` is sized once to hold the largest words of each parity side by side, and each
    /// step rewrites one half into the other. At the end `buf` holds word `n` (its capacity
    /// is kept, so deriving again into it allocates nothing).
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] when a word would have more than `limits.max_modules`
    /// modules or the buffer would take more than `limits.max_bytes` bytes; `buf` is left
    /// as it was then.
    pub(super) fn derive_into(
        &self,
        n: u32,
        buf: &mut SymbolVec,
        limits: &Limits,
    ) -> Result<(), Error> {
        let plan = self.plan(n, limits)?;
        match &self.one.flat {
            Flat::Ascii(_) => {
                if !matches!(buf, SymbolVec::Ascii(_)) {
                    *buf = SymbolVec::Ascii(Vec::new());
                }
                if let SymbolVec::Ascii(v) = buf {
                    self.run(&plan, v);
                }
            }
            Flat::Chars(_) => {
                if !matches!(buf, SymbolVec::Chars(_)) {
                    *buf = SymbolVec::Chars(Vec::new());
                }
                if let SymbolVec::Chars(v) = buf {
                    self.run(&plan, v);
                }
            }
        }
        Ok(())
    }

    /// Runs the derivation of `plan` in `buf`.
    fn run<S: Widen<S>>(&self, plan: &Plan, buf: &mut Vec<S>) {
        let Some(one) = S::of(&self.one.flat) else {
            return;
        };
        let power = self
            .power
            .as_ref()
            .and_then(|(_, t)| S::of(&t.flat).map(|flat| (t, flat)));
        if buf.capacity() < plan.size {
            // The old contents are overwritten anyway: rather than growing (copying them)
            // and filling with zeros, take fresh zeroed memory, which for a large buffer
            // comes from the operating system already zeroed, so nothing is written twice.
            *buf = vec![S::default(); plan.size];
        } else if buf.len() < plan.size {
            buf.resize(plan.size, S::default());
        }
        let last = plan.words.len() - 1;
        let (same, other) = buf.split_at_mut(plan.half);
        let first: &mut [S] = if last.is_multiple_of(2) { same } else { other };
        let axiom = symbols_of(one, self.axiom);
        if let Some(dst) = first.get_mut(..axiom.len()) {
            dst.copy_from_slice(axiom);
        }
        for (j, pair) in plan.words.windows(2).enumerate() {
            let [(from, len), (to, _)] = [pair[0], pair[1]];
            let len = usize::try_from(len).unwrap_or(usize::MAX);
            let (same, other) = buf.split_at_mut(plan.half);
            // Word `j` of the plan is in the first half when `last − j` is even.
            let (src, dst) = if (last - j).is_multiple_of(2) {
                (&*same, other)
            } else {
                (&*other, same)
            };
            let src = src.get(..len).unwrap_or(&[]);
            match power {
                Some((table, flat)) if to - from > 1 => table.fill(flat, src, dst),
                _ => self.one.fill(one, src, dst),
            };
        }
        let last_len = plan.words.last().map_or(0, |w| w.1);
        buf.truncate(usize::try_from(last_len).unwrap_or(usize::MAX));
    }

    /// The entry of `c` in the one-step table: its successor, or `None` for a non-ASCII
    /// symbol without a production.
    #[inline]
    pub(super) fn entry(&self, c: char) -> Option<Entry> {
        self.one.entry(c)
    }

    /// Symbol `i` of the one-step table (`'\0'` past its end).
    #[inline]
    pub(super) fn flat_symbol(&self, i: usize) -> char {
        self.one.flat.symbol(i)
    }

    /// Rewrites `word` once. The next length is computed first and checked against
    /// `limits`; then the word is allocated once and filled.
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] when the next word would have more than
    /// `limits.max_modules` modules or take more than `limits.max_bytes` bytes; nothing has
    /// been allocated for it then.
    pub(super) fn rewrite(
        &self,
        word: SymbolSlice<'_>,
        limits: &Limits,
    ) -> Result<SymbolVec, Error> {
        let one = &self.one;
        Ok(match (&one.flat, word) {
            (Flat::Ascii(flat), SymbolSlice::Ascii(w)) => {
                SymbolVec::Ascii(rewrite_with(one, flat, w, limits)?)
            }
            (Flat::Chars(flat), SymbolSlice::Ascii(w)) => {
                SymbolVec::Chars(rewrite_with(one, flat, w, limits)?)
            }
            (Flat::Chars(flat), SymbolSlice::Chars(w)) => {
                SymbolVec::Chars(rewrite_with(one, flat, w, limits)?)
            }
            (Flat::Ascii(flat), SymbolSlice::Chars(w)) => {
                // A word stored as `char`s for an ASCII system: not one of its own words,
                // which are all ASCII. Its symbols without productions stay as they are, so
                // the result is `char`s too.
                let wide: Vec<char> = flat.iter().map(|&b| char::from(b)).collect();
                SymbolVec::Chars(rewrite_with(one, &wide, w, limits)?)
            }
        })
    }
}

/// `word` rewritten once by `table` (whose flat symbols are `flat`), checked against
/// `limits` before the result is allocated.
fn rewrite_with<I: Sym, O: Widen<I>>(
    table: &Successors,
    flat: &[O],
    word: &[I],
    limits: &Limits,
) -> Result<Vec<O>, Error> {
    let total = table.next_len(word);
    check(total, 0, Layout::of::<O>(), limits)?;
    // `check` bounds `total` by `max_modules: usize`.
    let total = usize::try_from(total).unwrap_or(usize::MAX);
    let mut out = vec![O::default(); total.saturating_add(O::BLOCK)];
    let written = table.fill(flat, word, &mut out);
    out.truncate(total.min(written));
    Ok(out)
}

/// The symbols of an entry of `flat`.
fn symbols_of<S>(flat: &[S], e: Entry) -> &[S] {
    let start = (e.start as usize).min(flat.len());
    let end = (start + e.len as usize).min(flat.len());
    &flat[start..end]
}

/// The memory of a word's symbols: bytes per symbol, symbols of padding.
#[derive(Clone, Copy, Debug)]
struct Layout {
    bytes: u64,
    block: u64,
}

impl Layout {
    fn of<S: Sym>() -> Self {
        Self {
            bytes: size_of::<S>() as u64,
            block: S::BLOCK as u64,
        }
    }
}

/// Checks a D0L word of `total` modules, in a buffer with `extra` more symbols (the copy
/// padding, the other half of a derivation buffer), against `limits`.
fn check(total: u64, extra: u64, layout: Layout, limits: &Limits) -> Result<(), Error> {
    let max_modules = u64::try_from(limits.max_modules).unwrap_or(u64::MAX);
    if total > max_modules {
        return Err(Error::LimitExceeded {
            what: "derived word (modules)",
            limit: max_modules,
            requested: total,
        });
    }
    let bytes = total
        .saturating_add(extra)
        .saturating_add(layout.block)
        .saturating_mul(layout.bytes);
    // Never more than a `Vec` can hold, whatever the limits say.
    let max_bytes = u64::try_from(limits.max_bytes)
        .unwrap_or(u64::MAX)
        .min(isize::MAX as u64);
    if bytes > max_bytes {
        return Err(Error::LimitExceeded {
            what: "derived word (bytes)",
            limit: max_bytes,
            requested: bytes,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LSystem;

    fn table(text: &str) -> D0lTable {
        LSystem::parse(text)
            .expect("parses")
            .d0l
            .expect("a D0L system")
    }

    #[test]
    fn tables_of_several_steps_stay_short() {
        // ABOP 1.9a: F becomes 14 symbols, 8 of them F: 118 after two steps, 950 after
        // three, 7606 after four (over the 1024 of a table).
        let koch = table("axiom: F-F-F-F\nF -> FF-F-F-F-F-F+F");
        let (k, t) = koch.power.as_ref().expect("a table of several steps");
        assert_eq!(*k, 3);
        assert_eq!(t.entry('F').map(|e| e.len), Some(950));
        assert_eq!(t.entry('-').map(|e| e.len), Some(1));
        // Successors of 600 symbols: 2 steps would be 1200.
        let long = table(&format!("axiom: A\nA -> AA{}", "+".repeat(598)));
        assert!(long.power.is_none());
        // No productions: every table is the identity, 8 steps at once.
        let none = table("axiom: F+F");
        assert_eq!(none.power.as_ref().map(|p| p.0), Some(MAX_POWER_STEPS));
    }

    #[test]
    fn derivations_of_every_length_agree_with_single_steps() {
        for (text, steps) in [
            ("axiom: F-F-F-F\nF -> FF-F-F-F-F-F+F", 8),
            ("axiom: X\nX -> F[+X]F[-X]+X\nF -> FF", 12),
            ("axiom: A\nA -> AB\nB -> A", 25),
            (
                "axiom: F\u{e9}\nF -> F\u{e9}F[-F]\n\u{e9} -> \u{e9}\u{e9}",
                10,
            ),
        ] {
            let t = table(text);
            let limits = Limits::default();
            let mut single = SymbolVec::default();
            t.derive_into(0, &mut single, &limits).expect("derives");
            let mut buf = SymbolVec::default();
            for n in 0..steps {
                if n > 0 {
                    single = t.rewrite(single.view(), &limits).expect("rewrites");
                }
                t.derive_into(n, &mut buf, &limits).expect("derives");
                assert!(buf.view() == single.view(), "{text} n = {n}");
            }
        }
    }
}
