"""Property tests: no input string makes the parser raise anything but TaskSpecError,
and randomly generated well-formed BTT strings parse back to what was generated."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from domains.arena import load_arena
from domains.errors import TaskSpecError
from domains.taskspec import parse_task

VALID = [
    "BTT<initialsituation(<S1,o1>);goalsituation(<S5,o1>)>",
    "BTT<initialsituation(<S1,(M20_100,S40_40_G)><S2,(F20_20_G,S40_40_B,F20_20_B)>);"
    "goalsituation(<S3,line(S40_40_G,F20_20_G)><D1,zigzag(F20_20_B,S40_40_B,M20_100)>)>",
    "BNT<(S5,S,3)(S6,N,3),(S7,N,3)(S3,S,3)>",
    "BMT<S5,S5,S4,line(S40_40_B,F20_20_B),S4>",
    "PPT<S3,(S40_40_B,F20_20_G),PP1>",
    "PPT<C1,PP1>",
    "PPT<T4,R20,PP1>",
]
ALPHABET = "<>(),;_ BTNMPSGDEW0123456789ozigline"
TYPES = ["F20_20_B", "F20_20_G", "S40_40_B", "S40_40_G", "M20_100", "M20", "M30", "R20", "V20"]
ARENA = load_arena()
PLACES = [p for p in ARENA.places if p not in ("START", "EXIT")]


def _parse_or_task_error(spec: str) -> None:
    try:
        parse_task(spec, ARENA)
    except TaskSpecError as exc:
        assert exc.column is None or 1 <= exc.column <= len(spec) + 1
        assert "\n" not in str(exc)


@settings(max_examples=400, deadline=None)
@given(st.text(max_size=80))
def test_arbitrary_text_raises_only_task_spec_error(spec: str) -> None:
    _parse_or_task_error(spec)


@settings(max_examples=400, deadline=None)
@given(st.text(alphabet=ALPHABET, max_size=60))
def test_grammar_alphabet_raises_only_task_spec_error(spec: str) -> None:
    _parse_or_task_error(spec)


@st.composite
def mutated(draw: st.DrawFn) -> str:
    spec = draw(st.sampled_from(VALID))
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(spec)))
        op = draw(st.sampled_from(["insert", "delete", "replace", "truncate", "duplicate"]))
        ch = draw(st.sampled_from(ALPHABET))
        if op == "insert":
            spec = spec[:i] + ch + spec[i:]
        elif op == "delete":
            spec = spec[:i] + spec[i + 1:]
        elif op == "replace":
            spec = spec[:i] + ch + spec[i + 1:]
        elif op == "truncate":
            spec = spec[:i]
        else:
            spec = spec[:i] + spec[i:i + 5] + spec[i:]
    return spec


@settings(max_examples=600, deadline=None)
@given(mutated())
def test_mutated_valid_strings_raise_only_task_spec_error(spec: str) -> None:
    _parse_or_task_error(spec)


@st.composite
def btt(draw: st.DrawFn) -> tuple[str, list[tuple[str, str]], list[tuple[str, str]]]:
    objects = draw(st.lists(st.sampled_from(TYPES), min_size=1, max_size=8))
    sources = draw(st.lists(st.sampled_from(PLACES), min_size=len(objects),
                            max_size=len(objects)))
    dests = draw(st.lists(st.sampled_from(PLACES), min_size=len(objects), max_size=len(objects)))
    order = draw(st.permutations(range(len(objects))))

    def entries(pairs: list[tuple[str, str]], configs: bool) -> str:
        out = []
        for place, t in pairs:
            form = draw(st.sampled_from(["bare", "paren", "line", "zigzag"] if configs
                                        else ["bare", "paren", "line"]))
            body = {"bare": t, "paren": f"({t})"}.get(form, f"{form}({t})")
            out.append(f"<{place},{body}>")
        return "".join(out)

    initial = list(zip(sources, objects, strict=True))
    goal = [(dests[i], objects[i]) for i in order]
    spec = (f"BTT<initialsituation({entries(initial, False)});"
            f"goalsituation({entries(goal, True)})>")
    return spec, initial, goal


@settings(max_examples=200, deadline=None)
@given(btt())
def test_generated_btt_strings_round_trip(case: tuple[str, list, list]) -> None:
    spec, initial, goal = case
    task = parse_task(spec, ARENA)
    canon = {"V20": "R20"}
    assert [(p.place, t) for p in task.initial for t in p.object_types] == [
        (place, canon.get(t, t)) for place, t in initial]
    assert [(g["place"], g["object_type"]) for g in task.to_json()["goals"]] == [
        (place, canon.get(t, t)) for place, t in goal]
