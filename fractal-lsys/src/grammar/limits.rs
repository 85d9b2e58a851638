//! Documented limits: on grammar texts (fixed) and on derivations (configurable).

/// The largest grammar text [`LSystem::parse`](crate::LSystem::parse) accepts, in bytes
/// (1 MiB).
pub const MAX_GRAMMAR_BYTES: usize = 1 << 20;

/// The most productions a grammar may have.
pub const MAX_PRODUCTIONS: usize = 4096;

/// How deeply an expression may nest: each parenthesis, function call, unary operator and
/// exponent of `^` opens one level. The parser stops with an error at this depth instead of
/// overflowing the stack.
pub const MAX_EXPR_DEPTH: usize = 64;

/// The most parameters a module may have, in a pattern (formal parameters), a successor or
/// the axiom. [`ModuleBuf`](crate::ModuleBuf) holds this many inline.
pub const MAX_MODULE_PARAMS: usize = 16;

/// The most formal parameters one production may have, in its contexts and predecessor
/// together.
pub const MAX_FORMAL_PARAMS: usize = 256;

/// The default for [`Limits::max_modules`]: 2²⁸ = 268 435 456 modules.
pub const DEFAULT_MAX_MODULES: usize = 1 << 28;

/// The default for [`Limits::max_bytes`]: 2 GiB.
pub const DEFAULT_MAX_BYTES: usize = 1 << 31;

/// The default for [`Limits::max_steps`]: 65 536 derivation steps.
pub const DEFAULT_MAX_STEPS: u32 = 1 << 16;

/// Bounds on a derivation, checked before the memory for a word is allocated, so that
/// unbounded growth ends in [`Error::LimitExceeded`](crate::Error::LimitExceeded) instead of
/// exhausting memory.
///
/// `max_modules` bounds every word of the derivation. `max_bytes` bounds the memory of a
/// word: its symbols, parameter offsets and parameters. A symbol takes 1 byte when the
/// grammar's axiom and successors are all ASCII (so every word it derives is) and 4 bytes
/// (a `char`) otherwise; a parameter offset 4 and a parameter 8. So a module with one
/// parameter takes 1 + 4 + 8 bytes, a module of a non-parametric ASCII word 1 byte.
///
/// * D0L systems: the exact lengths of all words are known from the symbol counts before
///   anything is rewritten, and the one buffer that holds the last word and the word the
///   last step rewrites (the one before it, or with a table of several steps an earlier
///   one), with a few symbols of padding each, is what `max_bytes` bounds.
/// * Other systems: each new word is bounded on its own, checked before each successor is
///   appended; while a step is computed the previous word is alive too (and, for
///   context-sensitive systems, a bracket table of 4 bytes a module), so the peak is about
///   twice the bound.
/// * The lazy [`LSystem::symbols`](crate::LSystem::symbols) never materialises the last
///   word, so only `max_steps` and, for context-sensitive systems, the eagerly derived words
///   before the last are bounded.
///
/// ```
/// use fractal_lsys::{Error, LSystem, Limits};
///
/// let algae = LSystem::parse("axiom: A\nA -> AB\nB -> A")?;
/// let small = Limits { max_modules: 100, ..Limits::default() };
/// // Lengths are Fibonacci numbers: 89 modules after 9 steps, 144 after 10.
/// assert_eq!(algae.derive_with(9, &small)?.len(), 89);
/// assert!(matches!(
///     algae.derive_with(10, &small),
///     Err(Error::LimitExceeded { limit: 100, requested: 144, .. })
/// ));
/// # Ok::<(), fractal_lsys::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Limits {
    /// The most modules a derived word may have.
    pub max_modules: usize,
    /// The most heap bytes a derived word may take.
    pub max_bytes: usize,
    /// The most derivation steps.
    pub max_steps: u32,
}

impl Limits {
    /// The defaults: [`DEFAULT_MAX_MODULES`], [`DEFAULT_MAX_BYTES`], [`DEFAULT_MAX_STEPS`].
    pub const DEFAULT: Self = Self {
        max_modules: DEFAULT_MAX_MODULES,
        max_bytes: DEFAULT_MAX_BYTES,
        max_steps: DEFAULT_MAX_STEPS,
    };
}

impl Default for Limits {
    fn default() -> Self {
        Self::DEFAULT
    }
}
