//! The lazy stream of the modules of a derived word.

use rand_pcg::Pcg64Mcg;

use super::buf::Buf;
use super::context::{Brackets, Context};
use super::d0l::D0lTable;
use super::engine::{Engine, step_rng};
use super::{LSystem, Limits, MAX_MODULE_PARAMS};
use crate::error::Error;
use crate::word::{Module, Word};

/// One module yielded by [`Symbols`]: a symbol and up to [`MAX_MODULE_PARAMS`] parameters,
/// held inline so that streaming does not allocate.
///
/// ```
/// use fractal_lsys::LSystem;
///
/// let sys = LSystem::parse("axiom: A(1)\nA(x) -> A(x+1)B")?;
/// let first = sys.symbols(2)?.next().expect("a module")?;
/// assert_eq!(first.symbol, 'A');
/// assert_eq!(first.params(), &[3.0]);
/// # Ok::<(), fractal_lsys::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModuleBuf {
    /// The symbol.
    pub symbol: char,
    len: u8,
    params: [f64; MAX_MODULE_PARAMS],
}

impl ModuleBuf {
    /// A module with the first [`MAX_MODULE_PARAMS`] of `params` (a parsed system never
    /// makes more).
    pub fn new(symbol: char, params: &[f64]) -> Self {
        let mut buf = [0.0; MAX_MODULE_PARAMS];
        let n = params.len().min(MAX_MODULE_PARAMS);
        buf[..n].copy_from_slice(&params[..n]);
        Self {
            symbol,
            // `n` is at most MAX_MODULE_PARAMS = 16.
            len: u8::try_from(n).unwrap_or(u8::MAX),
            params: buf,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &[f64] {
        &self.params[..usize::from(self.len).min(MAX_MODULE_PARAMS)]
    }

    /// The module as a borrowed [`Module`].
    pub fn as_module(&self) -> Module<'_> {
        Module {
            symbol: self.symbol,
            params: self.params(),
        }
    }
}

/// The modules of word `n` of a derivation, produced lazily; made by
/// [`LSystem::symbols`].
///
/// * For context-free systems (D0L, stochastic, parametric) the word is expanded depth
///   first: a stack of one successor per level, so memory is O(n × the longest successor)
///   whatever the length of the word, and a word far too large to store can be streamed to
///   a turtle. Stochastic choices use one generator per level, consumed in the order of that
///   level's modules, exactly as the eager [`LSystem::derive`] consumes them: both give the
///   same word.
/// * For context-sensitive systems words 0 to n − 1 are derived eagerly (within the
///   [`Limits`]) and the last step is streamed.
///
/// The items are `Result`s because evaluating a parametric successor can fail
/// ([`Error::Eval`]); after an error the stream ends.
#[derive(Debug)]
pub struct Symbols<'a> {
    inner: Inner<'a>,
}

#[derive(Debug)]
enum Inner<'a> {
    /// A D0L system: ranges of the successor table, one per level.
    D0l {
        table: &'a D0lTable,
        n: usize,
        stack: Vec<(u32, u32)>,
    },
    /// A context-free system: one successor buffer and generator per level.
    Tree(Box<Tree<'a>>),
    /// A context-sensitive system: the word before the last, rewritten module by module.
    Last(Box<Last<'a>>),
}

#[derive(Debug)]
struct Tree<'a> {
    /// Whether an error has ended the stream.
    failed: bool,
    engine: Engine<'a>,
    n: usize,
    levels: Vec<Buf>,
    next: Vec<usize>,
    depth: usize,
    rngs: Vec<Pcg64Mcg>,
}

#[derive(Debug)]
struct Last<'a> {
    /// Whether an error has ended the stream.
    failed: bool,
    engine: Engine<'a>,
    word: Word,
    brackets: Brackets,
    rng: Pcg64Mcg,
    index: usize,
    buf: Buf,
    pos: usize,
}

impl<'a> Symbols<'a> {
    pub(super) fn new(sys: &'a LSystem, n: u32, limits: &Limits) -> Result<Self, Error> {
        super::check_steps(n, limits)?;
        let levels = n as usize;
        let inner = if let Some(table) = &sys.d0l {
            let a = table.axiom;
            Inner::D0l {
                table,
                n: levels,
                stack: vec![(a.start, a.start.saturating_add(a.len))],
            }
        } else if sys.kind.context_sensitive {
            if n == 0 {
                let engine = Engine::new(sys);
                Inner::Last(Box::new(Last {
                    failed: false,
                    engine,
                    word: Word::new(),
                    brackets: Brackets::default(),
                    rng: step_rng(sys.seed, 0),
                    index: 0,
                    buf: Buf::from_word(&sys.axiom, sys.kind.parametric),
                    pos: 0,
                }))
            } else {
                let word = sys.derive_with(n - 1, limits)?;
                let brackets = Brackets::new(word.symbols());
                Inner::Last(Box::new(Last {
                    failed: false,
                    engine: Engine::new(sys),
                    word,
                    brackets,
                    rng: step_rng(sys.seed, n - 1),
                    index: 0,
                    buf: Buf::new(sys.kind.parametric, sys.ascii),
                    pos: 0,
                }))
            }
        } else {
            Inner::Tree(Box::new(Tree {
                failed: false,
                engine: Engine::new(sys),
                n: levels,
                levels: vec![Buf::from_word(&sys.axiom, sys.kind.parametric)],
                next: vec![0],
                depth: 1,
                rngs: (0..n).map(|k| step_rng(sys.seed, k)).collect(),
            }))
        };
        Ok(Self { inner })
    }
}

impl Tree<'_> {
    fn next(&mut self) -> Option<Result<ModuleBuf, Error>> {
        if self.failed {
            return None;
        }
        loop {
            let k = self.depth.checked_sub(1)?;
            let i = *self.next.get(k)?;
            let Some((symbol, params)) = self.levels.get(k).and_then(|b| b.get(i)) else {
                self.depth -= 1;
                continue;
            };
            self.next[k] += 1;
            // A symbol without productions stays itself down to the last level.
            if k >= self.n || self.engine.sys.rules.for_symbol(symbol).is_none() {
                return Some(Ok(ModuleBuf::new(symbol, params)));
            }
            // Copied: the next level is rewritten while this one is borrowed.
            let m = ModuleBuf::new(symbol, params);
            if self.levels.len() <= k + 1 {
                let sys = self.engine.sys;
                self.levels.push(Buf::new(sys.kind.parametric, sys.ascii));
                self.next.push(0);
            }
            let target = &mut self.levels[k + 1];
            target.clear();
            self.next[k + 1] = 0;
            let rng = self.rngs.get_mut(k)?;
            if let Err(e) = self
                .engine
                .apply(m.symbol, m.params(), None, rng, target, None)
            {
                self.failed = true;
                return Some(Err(e));
            }
            self.depth += 1;
        }
    }
}

impl Last<'_> {
    fn next(&mut self) -> Option<Result<ModuleBuf, Error>> {
        if self.failed {
            return None;
        }
        loop {
            if let Some((symbol, params)) = self.buf.get(self.pos) {
                self.pos += 1;
                return Some(Ok(ModuleBuf::new(symbol, params)));
            }
            let symbol = self.word.symbol(self.index)?;
            self.buf.clear();
            self.pos = 0;
            let ctx = Context {
                word: &self.word,
                index: self.index,
                brackets: &self.brackets,
            };
            let params = self.word.params(self.index);
            if let Err(e) = self.engine.apply(
                symbol,
                params,
                Some(ctx),
                &mut self.rng,
                &mut self.buf,
                None,
            ) {
                self.failed = true;
                return Some(Err(e));
            }
            self.index += 1;
        }
    }
}

/// The next symbol of a D0L stream expanded to depth `n` by `table`: the stack holds the
/// range of the successor being read at each level.
#[inline(always)]
fn d0l_next(table: &D0lTable, n: usize, stack: &mut Vec<(u32, u32)>) -> Option<char> {
    loop {
        let depth = stack.len();
        let top = stack.last_mut()?;
        if top.0 >= top.1 {
            stack.pop();
            continue;
        }
        let c = table.flat_symbol(top.0 as usize);
        top.0 += 1;
        if depth > n {
            return Some(c);
        }
        match table.entry(c) {
            Some(e) if e.rule => stack.push((e.start, e.start.saturating_add(e.len))),
            _ => return Some(c),
        }
    }
}

impl Iterator for Symbols<'_> {
    type Item = Result<ModuleBuf, Error>;

    /// Each kind of stream returns its item straight (a module is 136 bytes: an
    /// intermediate copy of it would cost as much as making it).
    fn next(&mut self) -> Option<Self::Item> {
        match &mut self.inner {
            Inner::D0l { table, n, stack } => {
                d0l_next(table, *n, stack).map(|c| Ok(ModuleBuf::new(c, &[])))
            }
            Inner::Tree(tree) => tree.next(),
            Inner::Last(last) => last.next(),
        }
    }
}
