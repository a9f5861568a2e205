"""Why one atom of the KB's answer set holds, or why it does not (``asppomdp kb --explain``).

The rules are the program's own: ``asp/kb.lp`` and the user rule files, read with clingo's
parser (:mod:`clingo.ast`). For an atom ``A`` each normal rule whose head unifies with ``A`` is
instantiated with that unifier (a part's parameters, ``t`` of ``step(t)``, are variables, and
``step(t)`` joins the body so only ground steps count), and its body is evaluated by clingo over
the answer set given as facts (:meth:`reasoning.kb.KnowledgeBase.model`: one stable model is its
own reduct, so ``not a`` is "a is not in the answer set"):

* ``A`` holds: the rules whose body holds, with the ground bodies, and recursively why their
  positive body atoms hold; a told atom is a leaf with its reports (source, step, confidence);
* ``A`` does not hold: no rule has its head (nothing derives it), or for each rule that could,
  the first body literal that fails (positive literals first, then the others in order): for
  ``not b`` that ``b`` holds (an exception, for a default), for ``b`` that nothing matches it.

The atom is a :class:`clingo.Symbol` (parse user text with :func:`parse_explained_atom`); rules
added to the evaluating control are ASTs, never text.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import clingo
from clingo import ast

from asppomdp.errors import KBError
from reasoning.conflicts import ToldFact
from reasoning.kbcontrol import ENCODING
from reasoning.signature import STATIC_PARTS, STATIC_PREDICATES, STEP, TELLABLE_PARTS, TOLD

__all__ = ["AtomExplanation", "RuleUse", "explain_atom", "parse_explained_atom"]

#: The parts of kb.lp the KB's whole-history program grounds: the statics, the tellable names and
#: the steps (a window's carried facts and the rolling program's externals stand for earlier
#: steps of the same program, and are left out).
_KB_PARTS = frozenset({"base", STEP, *STATIC_PARTS, *TELLABLE_PARTS.values()})
_TOLD_NAMES = {t.external: kind for kind, t in TOLD.items()}
_OK, _FIRE = "explain_ok__", "explain_fire__"
_LOC = ast.Location(ast.Position("<explain>", 1, 1), ast.Position("<explain>", 1, 1))


def parse_explained_atom(text: str) -> clingo.Symbol:
    """One ground atom such as ``-clmbstair(nao)`` or ``holds(in(printer1,lab),1)``, read by
    clingo's term parser (a term, never program text); KBError if it is not one."""
    try:
        sym = clingo.parse_term(text)
    except (RuntimeError, TypeError):
        raise KBError(f"--explain {text!r}: not a ground atom (e.g. -clmbstair(nao))") from None
    if sym.type != clingo.SymbolType.Function or not sym.name:
        raise KBError(f"--explain {text!r}: not an atom (a name with arguments)")
    return sym


@dataclass(frozen=True)
class _Rule:
    """A normal rule of the program, its part's parameters turned into variables."""

    index: int
    head: ast.AST  # the head's term (a function, maybe under a classical minus)
    body: tuple[ast.AST, ...]
    text: str
    where: str  # file:line
    part: str
    user: bool  # from a rule file (not kb.lp)

    @property
    def kind(self) -> str:
        """``fact`` (no body), ``default`` (a rule file's rule with ``not``), ``rule``."""
        if not self.body:
            return "fact"
        negated = any(_is_literal(b) and b.sign == ast.Sign.Negation for b in self.body)
        return "default" if self.user and negated else "rule"


@dataclass
class RuleUse:
    """One rule that derives the atom (``fired``) or could and does not (its ``failed`` literal)."""

    rule: str
    where: str
    kind: str  # "fact", "default" (a rule with `not`), "rule"
    body: list[tuple[str, bool]] = field(default_factory=list)  # ground literal, holds?
    failed: str | None = None  # the first literal that fails (absent atoms)
    failed_because: str | None = None
    because: list[AtomExplanation] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {
            "rule": self.rule,
            "where": self.where,
            "kind": self.kind,
            "body": [{"literal": lit, "holds": ok} for lit, ok in self.body],
            "failed": self.failed,
            "failed_because": self.failed_because,
            "because": [b.to_json() for b in self.because],
        }


@dataclass
class AtomExplanation:
    """Why ``atom`` holds (``holds``) or not: its reports if told, the rules that derive it or
    that could and fail."""

    atom: str
    holds: bool
    told: list[ToldFact] = field(default_factory=list)
    rules: list[RuleUse] = field(default_factory=list)
    text: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "atom": self.atom,
            "holds": self.holds,
            "text": self.text,
            "told": [f.to_json() for f in self.told],
            "rules": [r.to_json() for r in self.rules],
        }

    def lines(self, indent: int = 0) -> list[str]:
        """The explanation as indented sentences, the reasons of each rule under it."""
        pad = "  " * indent
        out = [pad + self.text]
        for r in self.rules:
            for b in r.because:
                out += b.lines(indent + 1)
        return out


# -- the program's rules ---------------------------------------------------------------------


class _Params(ast.Transformer):
    """A part's parameters (constants in the AST) become variables ``PARAM_<name>``."""

    def __init__(self, params: Sequence[str]) -> None:
        self.params = frozenset(params)

    def visit_SymbolicTerm(self, node: ast.AST) -> ast.AST:
        sym = node.symbol
        if sym.type == clingo.SymbolType.Function and not sym.arguments and sym.name in self.params:
            return ast.Variable(node.location, _param(sym.name))
        return node


class _Bind(ast.Transformer):
    """Variables bound in ``binding`` become the symbols they stand for."""

    def __init__(self, binding: dict[str, clingo.Symbol]) -> None:
        self.binding = binding

    def visit_Variable(self, node: ast.AST) -> ast.AST:
        sym = self.binding.get(node.name)
        return ast.SymbolicTerm(node.location, sym) if sym is not None else node


class _Vars(ast.Transformer):
    def __init__(self) -> None:
        self.names: list[str] = []

    def visit_Variable(self, node: ast.AST) -> ast.AST:
        if node.name != "_" and node.name not in self.names:
            self.names.append(node.name)
        return node


def _param(name: str) -> str:
    return f"PARAM_{name.upper()}"


def _is_literal(node: ast.AST) -> bool:
    return node.ast_type == ast.ASTType.Literal


def _positive_atom(node: ast.AST) -> bool:
    return (
        _is_literal(node)
        and node.sign == ast.Sign.NoSign
        and node.atom.ast_type == ast.ASTType.SymbolicAtom
    )


class _RuleReader:
    """Collects the normal rules of one file's statements, tracking its ``#program`` part."""

    def __init__(self, path: Path, is_kb: bool, rules: list[_Rule]) -> None:
        self.path, self.is_kb, self.rules = path, is_kb, rules
        self.part = "base"
        self.params: tuple[str, ...] = ()

    def __call__(self, stm: ast.AST) -> None:
        if stm.ast_type == ast.ASTType.Program:
            self.part = stm.name
            self.params = tuple(p.name for p in stm.parameters)
            return
        if stm.ast_type != ast.ASTType.Rule or (self.is_kb and self.part not in _KB_PARTS):
            return
        head = stm.head
        if not _is_literal(head) or head.atom.ast_type != ast.ASTType.SymbolicAtom:
            return  # constraints, choices and disjunctions derive no one atom here
        rule = _Params(self.params)(stm) if self.params else stm
        body = list(rule.body)
        if self.part == STEP and self.params:
            step = ast.Function(_LOC, STEP, [ast.Variable(_LOC, _param(self.params[0]))], 0)
            body.append(ast.Literal(_LOC, ast.Sign.NoSign, ast.SymbolicAtom(step)))
        where = f"{self.path.name}:{stm.location.begin.line}"
        self.rules.append(
            _Rule(
                len(self.rules),
                rule.head.atom.symbol,
                tuple(body),
                str(stm),
                where,
                self.part,
                not self.is_kb,
            )
        )


def read_rules(rule_files: Iterable[Path]) -> list[_Rule]:
    """The normal rules of kb.lp's grounded parts and of every part of the rule files."""
    rules: list[_Rule] = []
    for path, is_kb in [(ENCODING, True), *((Path(p), False) for p in rule_files)]:
        try:
            ast.parse_files([str(path)], _RuleReader(path, is_kb, rules))
        except RuntimeError as exc:
            raise KBError(f"rule file {path}: cannot be parsed ({exc})") from None
    return rules


def _unify(term: ast.AST, sym: clingo.Symbol, binding: dict[str, clingo.Symbol]) -> bool:
    """Bind ``term``'s variables so it equals ``sym``; False if it cannot (or is arithmetic)."""
    t = term.ast_type
    if t == ast.ASTType.Variable:
        if term.name == "_":
            return True
        known = binding.setdefault(term.name, sym)
        return known == sym
    if t == ast.ASTType.SymbolicTerm:
        return bool(term.symbol == sym)
    if t == ast.ASTType.UnaryOperation and term.operator_type == ast.UnaryOperator.Minus:
        arg = term.argument
        if sym.type == clingo.SymbolType.Function and not sym.positive:
            positive = clingo.Function(sym.name, sym.arguments, True)
            return arg.ast_type == ast.ASTType.Function and _unify(arg, positive, binding)
        if sym.type == clingo.SymbolType.Number:
            return _unify(arg, clingo.Number(-sym.number), binding)
        return False
    if t == ast.ASTType.Function:
        if term.external or sym.type != clingo.SymbolType.Function or not sym.positive:
            return False
        if term.name != sym.name or len(term.arguments) != len(sym.arguments):
            return False
        return all(_unify(a, s, binding) for a, s in zip(term.arguments, sym.arguments))
    return False


def _signature(term: ast.AST) -> tuple[str, int, bool] | None:
    if term.ast_type == ast.ASTType.UnaryOperation:
        inner = _signature(term.argument)
        return None if inner is None else (inner[0], inner[1], not inner[2])
    if term.ast_type == ast.ASTType.Function:
        return (term.name, len(term.arguments), True)
    if term.ast_type == ast.ASTType.SymbolicTerm and term.symbol.type == clingo.SymbolType.Function:
        s = term.symbol
        return (s.name, len(s.arguments), s.positive)
    return None


# -- evaluating bodies over the answer set ---------------------------------------------------


def _ground_symbol(node: ast.AST) -> clingo.Symbol | None:
    """The atom of a ground literal's term (None if it still has variables)."""
    seen = _Vars()
    seen(node)
    if seen.names:
        return None
    return clingo.parse_term(str(node))  # the program's own ground term, printed by clingo


def _body_order(body: Sequence[ast.AST]) -> list[ast.AST]:
    """Positive atoms first (they bind the variables), then the others in the rule's order."""
    return [b for b in body if _positive_atom(b)] + [b for b in body if not _positive_atom(b)]


class _Evaluator:
    """One clingo control holding the answer set as facts; rules' bodies evaluated over it."""

    def __init__(self, model: Sequence[clingo.Symbol]) -> None:
        self.model = frozenset(model)

    def run(self, queries: list[tuple[int, list[ast.AST]]]) -> dict[int, list[clingo.Symbol]]:
        """Each query ``(id, body)``: the tuples of its variables (in first-seen order) for
        which ``body`` holds; every prefix's truth under ``(id, k)`` keys of :attr:`prefix`."""
        ctl = clingo.Control(["--warn=none"])
        with ctl.backend() as backend:
            for sym in self.model:
                backend.add_rule([backend.add_atom(sym)])
        fires: dict[int, list[clingo.Symbol]] = {}
        self.prefix: set[tuple[int, int]] = set()
        self.unsafe: set[tuple[int, int]] = set()
        with ast.ProgramBuilder(ctl) as builder:
            for qid, body in queries:
                seen = _Vars()
                for b in body:
                    seen(b)
                args = [ast.Variable(_LOC, n) for n in seen.names]
                head = ast.Function(_LOC, _FIRE, [_num(qid), ast.Function(_LOC, "", args, 0)], 0)
                for stm in [_rule(head, body)] + [
                    _rule(ast.Function(_LOC, _OK, [_num(qid), _num(k)], 0), body[:k])
                    for k in range(len(body) + 1)
                ]:
                    try:
                        builder.add(stm)
                    except RuntimeError:
                        self.unsafe.add((qid, -1))
        ctl.ground([("base", [])])
        for atom in ctl.symbolic_atoms:
            s = atom.symbol
            if s.name == _FIRE and len(s.arguments) == 2:
                fires.setdefault(s.arguments[0].number, []).append(s.arguments[1])
            elif s.name == _OK and len(s.arguments) == 2:
                self.prefix.add((s.arguments[0].number, s.arguments[1].number))
        return fires


def _static(sym: clingo.Symbol) -> bool:
    """A sort or static atom of kb.lp (or ``step/1``): its own explanation says nothing."""
    return sym.name in STATIC_PREDICATES or sym.name == STEP


def _num(n: int) -> ast.AST:
    return ast.SymbolicTerm(_LOC, clingo.Number(n))


def _rule(head: ast.AST, body: Sequence[ast.AST]) -> ast.AST:
    lit = ast.Literal(_LOC, ast.Sign.NoSign, ast.SymbolicAtom(head))
    return ast.Rule(_LOC, lit, list(body))


# -- explanations ------------------------------------------------------------------------------


def _told_atom(sym: clingo.Symbol) -> clingo.Symbol | None:
    """``told_in(o,r,t)`` -> ``holds(in(o,r),t)`` (the told fact it stands for)."""
    kind = _TOLD_NAMES.get(sym.name)
    if kind is None or not sym.arguments:
        return None
    name, negated = kind
    fluent = clingo.Function(name, sym.arguments[:-1])
    return clingo.Function("holds", [fluent, sym.arguments[-1]], not negated)


class Explainer:
    """Explanations of atoms over one answer set, its rules and its told facts."""

    def __init__(
        self,
        model: Sequence[clingo.Symbol],
        rule_files: Iterable[Path],
        facts: Iterable[ToldFact] = (),
    ) -> None:
        self.model = frozenset(model)
        self.rules = read_rules(rule_files)
        self.reports: dict[clingo.Symbol, list[ToldFact]] = {}
        for f in facts:
            self.reports.setdefault(f.atom, []).append(f)

    def explain(self, atom: clingo.Symbol, depth: int = 3) -> AtomExplanation:
        return self._explain(atom, depth, set())

    def _candidates(self, atom: clingo.Symbol) -> list[tuple[_Rule, dict[str, clingo.Symbol]]]:
        out = []
        for rule in self.rules:
            binding: dict[str, clingo.Symbol] = {}
            if _unify(rule.head, atom, binding):
                out.append((rule, binding))
        return out

    def _explain(
        self, atom: clingo.Symbol, depth: int, seen: set[clingo.Symbol]
    ) -> AtomExplanation:
        holds = atom in self.model
        told = _told_atom(atom)
        exp = AtomExplanation(str(atom), holds)
        if told is not None:
            exp.told = self.reports.get(told, [])
            exp.text = _told_text(atom, told, exp.told, holds)
            return exp
        seen = seen | {atom}
        candidates = self._candidates(atom)
        bodies = [
            (rule, _body_order([_Bind(b)(lit) for lit in rule.body])) for rule, b in candidates
        ]
        ev = _Evaluator(list(self.model))
        fires = ev.run([(k, body) for k, (_, body) in enumerate(bodies)])
        for k, (rule, body) in enumerate(bodies):
            use = RuleUse(rule.text, rule.where, rule.kind)
            if holds:
                if k not in fires:
                    continue
                names = _Vars()
                for b in body:
                    names(b)
                values = fires[k][0].arguments
                ground = [_Bind(dict(zip(names.names, values)))(b) for b in body]
                use.body = [(str(g), True) for g in ground]
                if depth > 0:
                    for g in ground:
                        if _positive_atom(g):
                            sym = _ground_symbol(g.atom.symbol)
                            if sym is not None and sym not in seen and not _static(sym):
                                use.because.append(self._explain(sym, depth - 1, seen))
                exp.rules.append(use)
            else:
                ok = max((n for q, n in ev.prefix if q == k), default=-1)
                # ok == len(body) only over the atoms true in every answer set (rule files
                # with choices): the body holds there, the atom not in all of them
                lit = body[ok] if 0 <= ok < len(body) else None
                if lit is not None:
                    use.failed = str(lit)
                    use.failed_because = self._why_fails(lit)
                exp.rules.append(use)
        exp.text = _rules_text(atom, holds, exp.rules, bool(candidates))
        return exp

    def _why_fails(self, lit: ast.AST) -> str:
        if _is_literal(lit) and lit.atom.ast_type == ast.ASTType.SymbolicAtom:
            sym = _ground_symbol(lit.atom.symbol)
            if lit.sign == ast.Sign.Negation:
                return f"{sym} holds" if sym is not None else f"an atom matching {lit.atom} holds"
            if sym is not None:
                return f"{sym} does not hold"
            return f"no atom matches {lit.atom}"
        return f"{lit} is false"


def _told_text(
    ext: clingo.Symbol, told: clingo.Symbol, reports: list[ToldFact], holds: bool
) -> str:
    if not holds or not reports:
        return f"{told} is not told ({ext} is false)."
    said = "; ".join(f"{r.source}, step {r.step}, confidence {r.confidence:.2f}" for r in reports)
    return f"{told} is a told fact ({said})."


def _rules_text(atom: clingo.Symbol, holds: bool, uses: list[RuleUse], any_rule: bool) -> str:
    if not any_rule:
        return f"{atom} does not hold: no rule applies (no rule's head matches {atom})."
    if holds:
        parts = []
        for u in uses:
            if u.kind == "fact":
                parts.append(f"it is a fact ({u.where})")
            else:
                body = ", ".join(lit for lit, _ in u.body if not lit.startswith(f"{STEP}("))
                label = "the default" if u.kind == "default" else "the rule"
                parts.append(f"{label} {u.rule} ({u.where}) applies: {body}")
        return f"{atom} holds: " + "; ".join(parts) + "."
    parts = []
    for u in uses:
        label = "the default" if u.kind == "default" else "the rule"
        if u.failed is None:
            parts.append(f"{label} {u.rule} ({u.where}) is ground only for the KB's statics")
        else:
            parts.append(f"{label} {u.rule} ({u.where}) fails at {u.failed}: {u.failed_because}")
    return f"{atom} does not hold: " + "; ".join(parts) + "."


def explain_atom(
    model: Sequence[clingo.Symbol],
    rule_files: Iterable[Path],
    atom: clingo.Symbol,
    facts: Iterable[ToldFact] = (),
    depth: int = 3,
) -> AtomExplanation:
    """Why ``atom`` is in the answer set ``model`` (the KB's :meth:`~reasoning.kb.KnowledgeBase.
    model`) of kb.lp with ``rule_files`` and told ``facts``, or why it is not."""
    return Explainer(model, rule_files, facts).explain(atom, depth)
