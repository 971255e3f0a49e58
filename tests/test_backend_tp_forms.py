"""Every instruction form the TP back-end emits is one a real controller accepted: the
controller-verified catalogue in shared/corpus/fanuc-tp/rukus plus the forms quoted in
shared/reference/fanuc.md. Skips with a reason when shared/ is absent."""

from __future__ import annotations

import json
import re

import pytest

from arie_cli import ir
from arie_cli.backends.fanuc_tp import emit_tp
from test_ir_fixtures import PLANNED_PAIRS, crankshaft_pair, production_strategy

# Forms not quoted verbatim anywhere in shared/ but built only from quoted parts (two operands,
# no negative literal) -- one exception, PR[n]=JPOS, says so; each says why it is believed safe.
EXTRA = {
    "R[n]=N": "constant assignment, the one-operand case of R[1]=R[1]+1",
    "R[n]=PR[n,i]+N": "a PR element as an operand (PR[10,3]=PR[10,3]+50) assigned to a register",
    "R[n]=PR[n,i]-N": "as above with subtraction",
    "R[n]=R[n]*N": "two-operand register arithmetic (R[1]=R[1]+1) with *",
    "R[n]=R[n]+R[n]": "two-operand register arithmetic",
    "R[n]=R[n]-R[n]": "two-operand register arithmetic",
    "PR[n,i]=PR[n,i]-N": "PR[10,3]=PR[10,3]+50 with subtraction",
    "CALL NAME": "CALL NAME ; with the release program's name",
    "L PR[n] Nmm/sec TERM": "a PR target (L PR[1] R[1]mm/sec FINE) with a literal speed (L P[2] 20mm/sec FINE)",
    # the yaw probe (issue 10): the kept turn and its arithmetic
    "L P[n] Nmm/sec TERM Tool_Offset,PR[n]": "the motion option Tool_Offset,PR[n] that fanuc.md lists as "
                                             "seen on real controllers, on an accepted motion",
    "L P[n] Nmm/sec TERM Skip,LBL[n] Tool_Offset,PR[n]": "the two options fanuc.md lists as seen on real "
                                                         "controllers, Skip,LBL[n] and Tool_Offset,PR[n], together",
    "R[n]=R[n]": "register copy, the one-operand case of R[1]=R[1]+1",
    "R[n]=R[n]-N": "R[1]=R[1]+1 with subtraction",
    "R[n]=R[n]/N": "two-operand register arithmetic (R[1]=R[1]+1) with /",
    "R[n]=PR[n,i]-PR[n,i]": "two PR elements as operands (PR[10,3]=PR[10,3]+50), at most two operands",
    "PR[n]=PR[n]-PR[n]": "PR arithmetic with two operands (fanuc.md: a PR sum takes at most two operands)",
    "PR[n,i]=R[n]": "a register into a PR element (the PR[10,3]=... target of PR[10,3]=PR[10,3]+50)",
    "PR[n]=JPOS": "NOT built from quoted parts: the joint-space twin of the quoted PR[10]=LPOS (KAREL's "
                  "CURJPOS in shared/corpus/karel/accepted reads the same joints); the yaw probe reads J6 "
                  "with it. Believed, not verified on a controller",
}


def norm(body: str) -> str:
    b = body.strip()
    b = re.sub(r"^MESSAGE\[.*\]$", "MESSAGE[text]", b)
    b = re.sub(r"^CALL [A-Z_][A-Z0-9_]*$", "CALL NAME", b)
    b = re.sub(r"\b(PR?|R|DI|DO|LBL|SOFTFLOAT)\[(\d+|R\[\d+\])(:[^\]]*)?\]", r"\1[n]", b)
    b = re.sub(r"PR\[\d+,\d\]", "PR[n,i]", b)
    b = re.sub(r"(?<![A-Za-z_\]])\d*\.?\d+", "N", b)
    b = re.sub(r"(<>|<=|>=|<|>|=)(?=N|R\[)", "<cmp>", b) if b.startswith("IF ") else b
    b = re.sub(r"FINE|CNTN", "TERM", b)
    return re.sub(r"\s+", " ", b)


@pytest.fixture(scope="module")
def accepted(shared_dir):
    cat = shared_dir / "corpus" / "fanuc-tp" / "rukus" / "tp-syntax-verified.json"
    ref = shared_dir / "reference" / "fanuc.md"
    if not cat.exists() or not ref.exists():
        pytest.skip("shared/corpus or shared/reference/fanuc.md is absent")
    forms = set()
    for item in json.loads(cat.read_text())["items"].values():
        if item.get("verdict") in ("confirmed", "respelled") and item.get("stored"):
            forms.add(norm(item["stored"]))
    text = ref.read_text()
    for row in (l for l in text.splitlines() if l.startswith("|")):
        cell = row.rstrip("|").split("|")[-1]
        cell = re.sub(r"\([^)]*rejected[^)]*\)", "", cell)          # "(`Soft Float[1]` is rejected)"
        for span in re.findall(r"`([^`]+)`", cell):
            forms.add(norm(span.rstrip(" ;")))
    for line in re.findall(r"\d+:(.*?) +;", text):                     # controller-written /MN lines
        forms.add(norm(line[2:] if line.startswith("  ") else line))
    return forms


def _bodies(text: str):
    mn = text[text.index("/MN\n") + 4: text.index("/POS\n")]
    for line in mn.splitlines():
        m = re.match(r"^ *\d+:(?:([JLCA]) (.*)|  (.*)) ;$", line)
        yield (f"{m.group(1)} {m.group(2)}" if m.group(1) else m.group(3)).rstrip()


@pytest.mark.parametrize("pair_fn", PLANNED_PAIRS)
@pytest.mark.parametrize("cell_kw", [{}, {"contact_di": 4, "release_program": "OPEN_G",
                                          "hole_pose": ir.Pose(300.0, 20.0, 100.0, 20.0, -15.0, 70.0)}])
def test_every_emitted_form_was_accepted_by_a_controller(accepted, pair_fn, cell_kw):
    s = production_strategy(pair_fn, ir.Cell(**cell_kw), name="x")
    unknown = set()
    for body in _bodies(emit_tp(s)):
        if body.startswith("!"):
            continue
        f = norm(body)
        if f not in accepted and f not in EXTRA:
            unknown.add(f)
    assert not unknown, sorted(unknown)


def test_the_reference_rejects_the_wrong_spellings(accepted):
    assert norm("Soft Float[1]") not in accepted
    assert norm("SOFTFLOAT[1]") in accepted and norm("SKIP CONDITION DI[1]=ON") in accepted
