//! The general rewriting kernel (stochastic, context-sensitive, parametric): finds the
//! production that applies to one module, evaluates its successor and appends it.
//!
//! Stochastic choices use one [`Pcg64Mcg`] per derivation step, seeded from the system's
//! seed and the step number, and consumed left to right as the step's input word is
//! rewritten. The lazy [`Symbols`](super::Symbols) stream visits each level's modules in the
//! same order, so it makes the same choices.

use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::LSystem;
use super::Limits;
use super::buf::Buf;
use super::context::{Brackets, Context};
use super::rules::Production;
use crate::error::Error;
use crate::word::{SymbolSlice, Word};

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The generator of derivation step `step` (rewriting word `step` into word `step + 1`).
pub(super) fn step_rng(seed: u64, step: u32) -> Pcg64Mcg {
    let a = splitmix64(seed);
    let b = splitmix64(a ^ splitmix64(u64::from(step)));
    let c = splitmix64(b);
    Pcg64Mcg::new((u128::from(b) << 64) | u128::from(c))
}

/// A uniform number in `[0, 1)` with 53 random bits.
fn unit(rng: &mut Pcg64Mcg) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Rewrites modules of one system, with scratch space reused across calls.
#[derive(Debug)]
pub(super) struct Engine<'a> {
    pub(super) sys: &'a LSystem,
    vars: Vec<f64>,
    stack: Vec<f64>,
    args: Vec<f64>,
}

impl<'a> Engine<'a> {
    pub(super) fn new(sys: &'a LSystem) -> Self {
        Self {
            sys,
            vars: Vec::new(),
            stack: Vec::new(),
            args: Vec::new(),
        }
    }

    /// Rewrites `input` (word number `step`) into the next word.
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] when the next word would exceed `limits`,
    /// [`Error::Eval`] when a condition or a successor parameter is not finite.
    pub(super) fn step(&mut self, input: &Word, step: u32, limits: &Limits) -> Result<Word, Error> {
        match input.symbols() {
            SymbolSlice::Ascii(s) => self.step_over(input, s, step, limits),
            SymbolSlice::Chars(s) => self.step_over(input, s, step, limits),
        }
    }

    /// [`Engine::step`] with the symbols of `input` as they are stored.
    fn step_over<S: Copy + Into<char>>(
        &mut self,
        input: &Word,
        symbols: &[S],
        step: u32,
        limits: &Limits,
    ) -> Result<Word, Error> {
        let sys = self.sys;
        let mut rng = step_rng(sys.seed, step);
        let brackets = if sys.kind.context_sensitive {
            Brackets::new(input.symbols())
        } else {
            Brackets::default()
        };
        let mut out = Buf::new(sys.kind.parametric, sys.ascii);
        // An upper bound on the next word, to allocate once when it fits the limits.
        let mut bound_modules = 0usize;
        let mut bound_params = 0usize;
        for (i, &c) in symbols.iter().enumerate() {
            let c: char = c.into();
            let own = input.params(i).len();
            let (m, p) = sys
                .rules
                .for_symbol(c)
                .map_or((1, own), |r| (r.max_modules, r.max_params.max(own)));
            bound_modules = bound_modules.saturating_add(m);
            bound_params = bound_params.saturating_add(p);
        }
        out.reserve_bound(bound_modules, bound_params, limits);
        for (i, &c) in symbols.iter().enumerate() {
            let ctx = Context {
                word: input,
                index: i,
                brackets: &brackets,
            };
            self.apply(
                c.into(),
                input.params(i),
                Some(ctx),
                &mut rng,
                &mut out,
                Some(limits),
            )?;
        }
        out.into_word()
    }

    /// Appends to `out` what the module `symbol(params)` becomes: the successor of the first
    /// production that applies, or the module itself. Productions with a context are skipped
    /// when `ctx` is `None`. `limits` (when given) is checked before anything is appended.
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] and [`Error::Eval`], as for [`Engine::step`].
    pub(super) fn apply(
        &mut self,
        symbol: char,
        params: &[f64],
        ctx: Option<Context<'_>>,
        rng: &mut Pcg64Mcg,
        out: &mut Buf,
        limits: Option<&Limits>,
    ) -> Result<(), Error> {
        let sys = self.sys;
        let rules = &sys.rules;
        if let Some(entry) = rules.for_symbol(symbol) {
            for &g in &entry.groups {
                let Some(group) = rules.groups.get(g as usize) else {
                    continue;
                };
                let Some(lead) = rules.productions.get(group.lead()) else {
                    continue;
                };
                if usize::from(lead.arity) != params.len() {
                    continue;
                }
                self.vars.clear();
                self.vars.resize(usize::from(lead.slots), 0.0);
                let start = usize::from(lead.pred_slot);
                if let Some(dst) = self.vars.get_mut(start..start + params.len()) {
                    dst.copy_from_slice(params);
                }
                if lead.has_context() {
                    let Some(ctx) = ctx else {
                        continue;
                    };
                    if !ctx.matches(&lead.left, &lead.right, &sys.ignore_table, &mut self.vars) {
                        continue;
                    }
                }
                if let Some(cond) = &lead.condition {
                    let v = cond.eval(&self.vars, &mut self.stack);
                    if !v.is_finite() {
                        return Err(Error::Eval {
                            position: lead.position,
                            reason: format!(
                                "the condition of this production evaluates to {v} for `{symbol}` with parameters {params:?}"
                            ),
                        });
                    }
                    if v == 0.0 {
                        continue;
                    }
                }
                let chosen = if group.is_stochastic() {
                    group.choose(unit(rng))
                } else {
                    group.lead()
                };
                let Some(p) = rules.productions.get(chosen) else {
                    continue;
                };
                return self.emit(p, out, limits);
            }
        }
        if let Some(limits) = limits {
            out.make_room(1, params.len(), limits)?;
        }
        out.push(symbol, params);
        Ok(())
    }

    /// Evaluates the successor of `p` with the bound variables and appends it.
    fn emit(
        &mut self,
        p: &Production,
        out: &mut Buf,
        limits: Option<&Limits>,
    ) -> Result<(), Error> {
        if let Some(limits) = limits {
            out.make_room(p.successor.len(), p.successor_params, limits)?;
        }
        for m in &p.successor {
            self.args.clear();
            for (k, arg) in m.args.iter().enumerate() {
                let v = arg.eval(&self.vars, &mut self.stack);
                if !v.is_finite() {
                    return Err(Error::Eval {
                        position: p.position,
                        reason: format!(
                            "parameter {} of `{}` in the successor evaluates to {v}, which is not finite (variables: {:?})",
                            k + 1,
                            m.symbol,
                            self.vars
                        ),
                    });
                }
                self.args.push(v);
            }
            out.push(m.symbol, &self.args);
        }
        Ok(())
    }
}
