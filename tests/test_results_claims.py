"""What README.md and docs/results state of the decisive comparison (docs/method.md's
Endpoints) is what its result folder holds: the headline sentence is recomputed from
docs/results/fidelity/normalisation/summary.json's Holm families, and every table row the pages
quote from it is a row of its summary.md, so a republication cannot leave them stale. The
post hoc bullets of docs/results/README.md ("Earlier results") are checked number by number
against the result files each comes from (one test per bullet)."""

import json
import re
from pathlib import Path

import numpy as np
import yaml

from mlddpg.report.paper_numbers import PAPER_TABLE2
from mlddpg.report.stats import LEVEL, interval
from mlddpg.report.studies import normalisation as nm

ROOT = Path(__file__).resolve().parents[1]
RESULT = ROOT / "docs" / "results" / "fidelity" / "normalisation"
SUMMARY = json.loads((RESULT / "summary.json").read_text())
TABLE = set((RESULT / "summary.md").read_text().splitlines())
PAGES = {name: (ROOT / name).read_text() for name in
         ("README.md", "docs/results/README.md", "docs/results/fidelity.md")}


def _flat(text: str) -> str:
    return " ".join(text.split())


def test_the_headline_sentence_is_the_families():
    sentence = nm.headline_sentence(SUMMARY["primary"])
    for name in ("README.md", "docs/results/README.md"):
        assert sentence in _flat(PAGES[name]), f"{name} does not state: {sentence}"


def test_every_quoted_row_is_the_result_folders():
    for name, text in PAGES.items():
        rows = [line for line in text.splitlines() if line.startswith("| ERD ")]
        assert name == "README.md" or rows, f"{name} quotes no row of the comparison"
        for row in rows:
            assert row in TABLE, f"{name}: {row} is not a row of {RESULT / 'summary.md'}"


def test_the_families_are_the_per_seed_values():
    """Each co-primary difference recomputed from the per-seed raw final returns."""
    for letter, base in nm.BASELINES.items():
        for setting, m in SUMMARY["primary"][letter]["members"].items():
            cell = SUMMARY["cells"][setting]
            diff = [a - b for a, b in zip(cell["mlddpg"]["values"]["raw_final_return"],
                                          cell[base]["values"]["raw_final_return"])]
            assert abs(sum(diff) / len(diff) - m["mean"]) < 1e-9, (letter, setting)


def test_the_paper_s_numbers_quoted_are_the_paper_s():
    from mlddpg.report.paper_numbers import PAPER_HEADLINE, PAPER_TABLE2

    u, r = PAPER_HEADLINE["unrelated"], PAPER_HEADLINE["redundant"]
    assert f"+{u[0]}% final performance on o_unrelated, +{r[0]}% on o_redundant" in _flat(PAGES["README.md"])
    page = _flat(PAGES["docs/results/README.md"])
    pct = lambda v: f"{v:+.1f}%"  # noqa: E731
    assert (f"the paper states {', '.join(map(pct, u))} on o_unrelated and "
            f"{', '.join(map(pct, r))} on o_redundant") in page
    rf = {a: " / ".join(f"{PAPER_TABLE2[('arm2', 'unrelated', n)][a][2]:.2f}" for n in (15000, 30000, 90000))
          for a in ("ddpg", "mlddpg")}
    assert f"the paper's Table II gives DDPG {rf['ddpg']} and ML-DDPG {rf['mlddpg']} on o_unrelated" in page


EARLIER = json.loads((ROOT / "docs" / "results" / "metrics.json").read_text())


def _near(quoted: str, value: float) -> bool:
    """A number as a page rounds it: within half a unit of its last digit of ``value``
    (thousands separators allowed: "12,800")."""
    quoted = quoted.replace(",", "")
    digits = len(quoted.split(".")[1]) if "." in quoted else 0
    return abs(float(quoted) - value) <= 0.5 * 10 ** -digits + 1e-9


def _check(claims: list) -> None:
    """Each (text, quoted numbers, recorded values): the text is in docs/results/README.md (flat)
    and each quoted number is its recorded value within rounding."""
    page = _flat(PAGES["docs/results/README.md"])
    for text, quoted, values in claims:
        assert text in page, f"docs/results/README.md no longer states {text!r}: test the new wording"
        for q, v in zip(quoted, values, strict=True):
            assert _near(q, v), f"{text!r}: {q} against the recorded {v}"


def test_the_earlier_runs_bullets_are_its_metrics():
    """docs/results/README.md's first moved bullets (the paper protocol's run, post hoc) against
    that run's metrics.json: each quoted number within rounding of the recorded one."""
    arm = EARLIER["arm2"]
    raw = {(o, n): arm[o][n]["paired"]["raw_final_return"] for o in ("unrelated", "redundant")
           for n in ("15000", "30000", "90000")}
    red = [raw[("redundant", n)]["mean"] for n in ("15000", "30000", "90000")]
    un15 = raw[("unrelated", "15000")]
    dist = {a: [arm[o][n][a]["final_distance"] for o in ("unrelated", "redundant")
                for n in ("15000", "30000", "90000")] for a in ("mlddpg", "ddpg")}
    rf = {a: [arm["unrelated"][n][a]["final_return"] for n in ("15000", "30000", "90000")]
          for a in ("mlddpg", "ddpg")}
    heads = EARLIER["headline_percentages"]
    claims = [
        ("+97 and +61 on o_unrelated at 30K and 90K", ["+97", "+61"],
         [raw[("unrelated", "30000")]["mean"], raw[("unrelated", "90000")]["mean"]]),
        ("+117 to +187 on o_redundant", ["+117", "+187"], [min(red), max(red)]),
        ("at 15K on o_unrelated +60 [-15, +135] includes 0", ["+60", "-15", "+135"],
         [un15["mean"], un15["ci_low"], un15["ci_high"]]),
        ("final tip distance is 0.03-0.07 m, DDPG's 0.17-0.30 m", ["0.03", "0.07", "0.17", "0.30"],
         [min(dist["mlddpg"]), max(dist["mlddpg"]), min(dist["ddpg"]), max(dist["ddpg"])]),
        ("(-0.17/-0.13/-0.10 vs -0.18/-0.21/-0.22;", ["-0.17", "-0.13", "-0.10", "-0.18", "-0.21", "-0.22"],
         rf["mlddpg"] + rf["ddpg"]),
        ("(+51.7% final performance, -18.9% rise, -7.9% settling;", ["+51.7", "-18.9", "-7.9"],
         [heads["unrelated"]["ours"][k] for k in ("final_performance", "rise", "settling")]),
        ("the final performance has (+21.7% against +8.1%)", ["+21.7"],
         [heads["redundant"]["ours"]["final_performance"]]),
        ("the times do not (-24% against", ["-24"], [heads["redundant"]["ours"]["rise"]]),
    ]
    _check(claims + _paper_claims(raw))


def _paper_claims(raw: dict) -> list:
    """The paper's own numbers those bullets quote (its Table II and headline percentages) and
    the count of settings and seeds."""
    from mlddpg.report.paper_numbers import PAPER_HEADLINE, PAPER_TABLE2

    u, r = PAPER_HEADLINE["unrelated"], PAPER_HEADLINE["redundant"]
    rf = [PAPER_TABLE2[("arm2", "unrelated", n)][a][2] for a in ALGOS[::-1] for n in (15000, 30000, 90000)]
    wins = sum(d["ci_low"] > 0 for d in raw.values())
    seeds = {c["n_seeds"] for c in _arm_cells(EARLIER)}
    return [
        ("ML-DDPG beats DDPG in 5 of 6 settings, paired over 5 seeds", ["5", "6", "5"],
         [wins, len(raw), *seeds]),
        ("the paper's -0.18/-0.16/-0.13 vs -0.22/-0.24/-0.19)",
         ["-0.18", "-0.16", "-0.13", "-0.22", "-0.24", "-0.19"], rf),
        ("the paper +37.8%, -29%, -36.2%)", ["+37.8", "-29", "-36.2"], list(u)),
        ("(+21.7% against +8.1%)", ["+8.1"], [r[0]]),
        ("(-24% against +28.7% and +39%)", ["+28.7", "+39"], list(r[1:])),
    ]


RESULTS = ROOT / "docs" / "results"
SIZES, ALGOS = ("15000", "30000", "90000"), ("ddpg", "mlddpg")


def _json(rel: str) -> dict:
    return json.loads((RESULTS / rel).read_text())


def _yaml(rel: str) -> dict:
    return yaml.safe_load((RESULTS / rel).read_text())


def _arm_cells(metrics: dict) -> list[dict]:
    """The 12 arm cells (obs x ERD size x algorithm) of a paper-protocol metrics.json, in one order."""
    return [metrics["arm2"][o][n][a] for o in ("unrelated", "redundant") for n in SIZES for a in ALGOS]


def _minus(cells: dict, a: str, b: str) -> dict:
    """``a`` minus ``b`` seed by seed on the raw final return, with the report's t-interval."""
    x, y = cells[a], cells[b]
    assert x["seeds"] == y["seeds"], (a, b)
    return interval(np.subtract(x["per_seed"]["raw_final_return"], y["per_seed"]["raw_final_return"]))


def _ci(m: dict) -> list[float]:
    return [m["mean"], m["ci_low"], m["ci_high"]]


def _md_rows(text: str, first: str) -> list[list[str]]:
    """The cells of every markdown table row that starts with ``first``."""
    return [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in text.splitlines() if line.startswith(first)]


def test_the_time_columns_bullet_is_its_metrics():
    """"The time columns are not reproduced": the seed-averaged tau_rise of the 12 arm cells,
    their per-seed t-interval widths, the shift from the previous run (previous/metrics.json),
    tau_s plain and robust, against the paper's Table II (paper_numbers.PAPER_TABLE2)."""
    now, before = _arm_cells(EARLIER), _arm_cells(_json("previous/metrics.json"))
    rise = [c["rise_time"] / 1000 for c in now]
    width = [(c["seed_rise_time"]["ci_high"] - c["seed_rise_time"]["ci_low"]) / 1000 for c in now]
    shift = [abs(a["rise_time"] - b["rise_time"]) / 1000 for a, b in zip(now, before, strict=True)]
    settle = [c[k] / 1000 for c in now for k in ("settling_time", "settling_time_robust")]
    paper = [cell[a][0] for cell in PAPER_TABLE2.values() for a in ALGOS]
    train = _yaml("params.yaml")["train"]
    steps = train["steps"] / 1000
    assert train["tau"] == float("1e-3")   # exact: _near's rounding does not read "1e-3"
    _check([
        ("the critic's slow lookahead at tau = 1e-3 but not isolated", [], []),
        ("tau_rise 7-23K learning steps against the paper's 1.9-11.3K", ["7", "23", "1.9", "11.3"],
         [min(rise), max(rise), min(paper), max(paper)]),
        ("with per-seed intervals 4-30K wide", ["4", "30"], [min(width), max(width)]),
        ("shifts of up to 15K between two runs of the same protocol", ["15"], [max(shift)]),
        ("tau_s lies at 24.6-40K of the 40K-step run in every cell", ["24.6", "40", "40"],
         [min(settle), max(settle), steps]),
    ])


def test_the_noise_inputs_bullet_is_its_probe():
    """The share of layer 1's weight on o_unrelated's noise inputs, each arm ERD size's probe."""
    share = {a: [100 * EARLIER["arm2"]["unrelated"][n][a]["probe"]["noise_weight_share"] for n in SIZES]
             for a in ALGOS}
    _check([("(2.4-3.0% of its weight on the arm, against DDPG's 48-50%)", ["2.4", "3.0", "48", "50"],
             [min(share["mlddpg"]), max(share["mlddpg"]), min(share["ddpg"]), max(share["ddpg"])])])


def _octopus_claims() -> list[list[str]]:
    """docs/results/README.md's per-seed table of studies/fidelity/octopus_claims.py on this run
    (run, seed, first touch, last 10 touching, final policy, after 2 s random, beyond +-5 std,
    max abs command): the only committed record of the first touches (the curves are not
    committed). Its o_unrelated rows are checked against the committed eval JSONs."""
    rows = _md_rows(PAGES["docs/results/README.md"], "| octopus-")
    assert len(rows) == 12 and all(len(r) == 8 for r in rows)
    for algo in ALGOS:
        ev = _json(f"figures/eval-octopus-unrelated-90000-{algo}.json")
        gen = ev["generalisation"]
        warm, after = gen["random_actions"], {s["seed"]: s for s in gen["seeds"]}
        mine = {int(r[1]): r for r in rows if r[0] == f"octopus-unrelated-90000-{algo}"}
        for s in ev["seeds"]:
            r, g = mine[s["seed"]], after[s["seed"]]
            assert _near(r[6], s["saturation_share"]), (algo, s["seed"])
            assert r[4] == (f"{s['steps']} actions" if s["terminated"] else "no touch"), (algo, r)
            assert r[5] == (f"{g['steps'] - warm} actions" if g["terminated"] else "no touch"), (algo, r)
    return rows


def test_the_octopus_bullet_is_its_metrics():
    """"On the octopus": the paired raw final returns (metrics.json), the first touches and the
    share beyond the saturation bound (the per-seed claims table), the excitation (params.yaml)."""
    paired = {o: EARLIER["octopus"][o]["90000"]["paired"]["raw_final_return"]
              for o in ("unrelated", "redundant")}
    rows = _octopus_claims()
    first = [float(r[2].replace(",", "")) for r in rows]
    beyond = [100 * float(r[6]) for r in rows]
    octo = _yaml("params.yaml")["octopus"]
    _check([
        ("on o_unrelated (-12 [-108, +85])", ["-12", "-108", "+85"], _ci(paired["unrelated"])),
        ("worse on o_redundant (-65 [-115, -16])", ["-65", "-115", "-16"], _ci(paired["redundant"])),
        ("the first touch of the food comes at 5,300-12,800 learning steps", ["5,300", "12,800"],
         [min(first), max(first)]),
        ("also reaches it after 2 s of random excitation", ["2"],
         [octo["random_actions"] * octo["control_dt"]]),
        ("44-95% of both algorithms' final commands lie beyond the saturation bound", ["44", "95"],
         [min(beyond), max(beyond)]),
    ])
    touching = [r for r in rows if r[4] != "no touch"]
    assert touching and all(r[5] != "no touch" for r in touching), "a final policy loses the food after 2 s"


def test_the_controls_bullet_is_its_reports():
    """"Controls" (the 96a8cec run): controls/report-30000 and controls/tau-report-30000."""
    base = _json("controls/report-30000/metrics.json")["arm2"]
    tau = _json("controls/tau-report-30000/metrics.json")["arm2"]
    raw = {(o, a): base[o]["30000"][a]["raw_final_return"] for o in ("unrelated", "redundant", "state")
           for a in base[o]["30000"] if a != "paired"}
    for o in ("unrelated", "redundant"):
        assert raw[(o, "mlddpg-random")] < min(raw[(o, "ddpg")], raw[(o, "mlddpg")]), o
    assert raw[("state", "ddpg")] <= raw[("unrelated", "ddpg")], "DDPG on the state is better"
    assert _yaml("previous/params.yaml")["controls"]["tau"] == float("1e-2")
    _check([("At tau = 1e-2 ML-DDPG's advantage stays (+66, +87)", ["+66", "+87"],
             [tau[o]["30000"]["paired"]["raw_final_return"]["mean"] for o in ("unrelated", "redundant")])])


def _stage_seconds(rel: str) -> dict[str, int]:
    """A stage_times.md's per-stage table: stage -> wall time [s], in the log's order."""
    return {r[0]: int(r[1]) for r in _md_rows((RESULTS / rel).read_text(), "| ")
            if len(r) == 2 and r[1].isdigit()}


def test_the_wall_time_bullet_is_its_stage_times():
    """"Wall time": the arm's stages of stage_times.md (52.9 min), the section's estimate with
    the first four DDPG stages contended (every DDPG stage at 204 s, the ML-DDPG stages' mean,
    to 231 s, the slowest uncontended DDPG stage), the speed against the previous run's
    ML-DDPG stages (previous/stage_times.md) and that run's published 24 minutes."""
    arm = {k: v for k, v in _stage_seconds("stage_times.md").items() if "@arm2" in k}
    ddpg = [v for k, v in arm.items() if k.startswith("ddpg@")]
    mlddpg = [v for k, v in arm.items() if k.startswith("mlddpg@")]
    before = [v for k, v in _stage_seconds("previous/stage_times.md").items()
              if k.startswith("mlddpg@arm2")]
    rest = sum(arm.values()) - sum(ddpg)
    quick = (rest + len(ddpg) * np.mean(mlddpg)) / 60
    slow = (rest + len(ddpg) * max(ddpg[4:])) / 60
    seeds = {c["n_seeds"] for c in _arm_cells(EARLIER)}
    prev = re.search(r"\(12 settings x 5 seeds\): about (\d+) minutes, target <= (\d+)",
                     (RESULTS / "previous" / "README.md").read_text())
    assert prev, "previous/README.md no longer states its wall time"
    _check([
        ("the 2-link arm protocol (12 settings x 5 seeds) took 52.9 minutes", ["12", "5", "52.9"],
         [len(ddpg) + len(mlddpg), *seeds, sum(arm.values()) / 60]),
        ("(about 47-50 uncontended, an estimate)", ["47", "50"], [quick, slow]),
        ("about half as fast as the one", ["0.5"], [np.mean(before) / np.mean(mlddpg)]),
        ("measured 24 minutes before (target <= 30 there)", ["24", "30"], [float(prev[1]), float(prev[2])]),
    ])


def test_the_other_benchmarks_bullet_is_gym_metrics():
    """"Other benchmarks": gym/metrics.json's paired raw final returns, seeds and ERD size, and
    gym/params.yaml's learning steps; on Pendulum-v1 no run ends above the zero-action return."""
    gym = _json("gym/metrics.json")
    reacher = {o: gym["Reacher-v5"][o]["30000"] for o in ("unrelated", "redundant")}
    pendulum = [gym["Pendulum-v1"][o]["30000"][a]["raw_final_return"] for o in ("unrelated", "redundant")
                for a in ALGOS]
    assert max(pendulum) < gym["zero_action_return"]["Pendulum-v1"], "a Pendulum-v1 run learned"
    seeds = {c["paired"]["n_pairs"] for c in reacher.values()}
    seeds |= {c[a]["n_seeds"] for c in reacher.values() for a in ALGOS}
    (size,) = gym["Reacher-v5"]["unrelated"]
    diff = [_ci(c["paired"]["raw_final_return"]) for c in reacher.values()]
    _check([
        ("(+1.09 [+0.64, +1.59] and +0.83 [+0.58, +1.13], percentile bootstrap over 5 seeds, 30K ERD, "
         "20K steps)", ["+1.09", "+0.64", "+1.59", "+0.83", "+0.58", "+1.13", "5", "30", "20"],
         [*diff[0], *diff[1], *seeds, int(size) / 1000, _yaml("gym/params.yaml")["train"]["steps"] / 1000]),
    ])


def _bc_costs(arm: dict) -> list[dict]:
    """TD3+BC minus TD3 on the same layer 1, seeds and data, for the 8 arm cells of modern.md
    (its recipe: metrics.json's per-seed raw returns through ``report.stats.interval``)."""
    return [_minus(arm[o]["30000"], layer + "+td3bc", layer + "+td3") for o in ("unrelated", "redundant")
            for layer in ("ddpg", "mlddpg", "mlddpg:reward", "ddpg:predictive/aux")]


def test_the_learners_bullet_is_modern_metrics():
    """"Learners under each layer 1": modern/metrics.json's study section (each learner x layer 1
    against the paper's ML-DDPG and against the learner's end-to-end run) and its per-seed cells."""
    modern = _json("modern/metrics.json")
    study = modern["study"]
    gain = {(e, o, v): study[e][o]["30000"][v]["vs_end_to_end"]
            for e, o, v in [("arm2", "unrelated", "mlddpg+td3bc"), ("arm2", "redundant", "mlddpg+td3bc"),
                            ("Reacher-v5", "unrelated", "mlddpg+td3bc"), ("arm2", "redundant", "mlddpg+td3")]}
    for g in gain.values():   # the report's 95% t-interval of the values it keeps
        again = interval(g["raw_final_return"]["values"])
        assert again["method"] == g["raw_final_return"]["method"] == "t-interval"
        assert np.allclose(_ci(again), _ci(g["raw_final_return"]), rtol=0, atol=1e-9)
    (pairs,) = {g["n_pairs"] for g in gain.values()}
    above = [(e, o, v) for e in study for o in study[e] for v, c in study[e][o]["30000"].items()
             if "+td3" in v and c["vs_paper"]["raw_final_return"]["mean"] > 0]
    assert not above, f"above the paper's ML-DDPG: {above}"
    costs = [-m["mean"] for m in _bc_costs(modern["arm2"]) if m["ci_high"] < 0]
    raw = [_ci(g["raw_final_return"]) for g in gain.values()]
    _check([
        ("(+40.2 [+32.8, +47.6] and +58.9 [+18.2, +99.6] on the arm, +1.77 [+1.33, +2.22] on Reacher-v5; "
         "5 seeds paired, 95% t-intervals)",
         ["+40.2", "+32.8", "+47.6", "+58.9", "+18.2", "+99.6", "+1.77", "+1.33", "+2.22", "5"],
         [*raw[0], *raw[1], *raw[2], pairs]),
        ("it lifts TD3 on o_redundant by +360 [+285, +435]", ["+360", "+285", "+435"], raw[3]),
        ("costs 256-341 in six of eight arm cells", ["256", "341", "6", "8"],
         [min(costs), max(costs), len(costs), len(_bc_costs(modern["arm2"]))]),
    ])


def test_the_representation_bullet_is_its_metrics():
    """"Representation objectives": representation/metrics.json (the 2026-12-24 run), each layer
    1 minus the paper's L_m by representation/report.md's recipe (``report.stats.interval`` of
    the per-seed differences), the reconstruction layer's probe and params.yaml's hidden units."""
    metrics = _json("representation/metrics.json")["arm2"]
    arm = {o: metrics[o]["30000"] for o in ("unrelated", "redundant")}
    un = arm["unrelated"]
    minus = {(o, v): _minus(c, v, "mlddpg") for o, c in arm.items() for v in c
             if v not in ("mlddpg", "paired")}
    assert not [k for k, d in minus.items() if d["ci_low"] > 0], "a layer 1 is shown better than L_m"
    aux = [_minus(c, v, "ddpg") for c in arm.values()
           for v in ("ddpg:predictive/aux", "ddpg:self-predictive/aux")]
    assert all(d["ci_low"] <= 0 for d in aux), "an auxiliary layer 1 is shown better than plain DDPG"
    (n,) = {d["n"] for d in minus.values()}
    m = {v: minus[("unrelated", v)] for v in ("mlddpg:self-predictive", "mlddpg:multistep", "mlddpg:sale",
                                              "mlddpg:reconstruction", "ddpg:predictive/aux")}
    _check([
        ("(5 seeds, paired, 95% t-intervals)", ["5", "95"], [n, 100 * LEVEL]),
        ("and 5-step latent-rollout objectives", ["5"],
         [_yaml("representation/params.yaml")["pretrain"]["horizon"]]),
        ("(-13 [-50, +24] and", ["-13", "-50", "+24"], _ci(m["mlddpg:self-predictive"])),
        ("and -13 [-77, +50] on o_unrelated)", ["-13", "-77", "+50"], _ci(m["mlddpg:multistep"])),
        ("TD7's SALE is worse (-134 [-255, -13])", ["-134", "-255", "-13"], _ci(m["mlddpg:sale"])),
        ("the autoencoder ends 187 below and puts 71% of its weight on o_unrelated's noise inputs",
         ["187", "71"], [-m["mlddpg:reconstruction"]["mean"],
                         100 * un["mlddpg:reconstruction"]["probe"]["noise_weight_share"]]),
        ("ends below the frozen predictive layer (-36 [-58, -15])", ["-36", "-58", "-15"],
         _ci(m["ddpg:predictive/aux"])),
        ("of its 100 units (the collapse probes)", ["100"],
         [_yaml("representation/params.yaml")["network"]["hidden"]]),
    ])


def test_the_online_bullet_is_its_metrics():
    """"Learning online": online/metrics.json (the arm, online, its replays and the offline runs
    of the same report), online/plants/metrics.json (Pendulum-v1) and online/params.yaml."""
    metrics = _json("online/metrics.json")
    online = metrics["online"]["arm2"]
    params = _yaml("online/params.yaml")
    best = online["unrelated"]["online/mlddpg"]["raw_final_return"]
    offline = [metrics["arm2"]["unrelated"][n]["mlddpg"]["raw_final_return"] for n in SIZES]
    every = [c["raw_final_return"] for obs in metrics["arm2"].values() for n in obs.values()
             for a, c in n.items() if a != "paired"]
    every += [c["raw_final_return"] for obs in online.values() for a, c in obs.items() if a != "paired"]
    assert max(every) == best, "online ML-DDPG on o_unrelated is not the best arm policy"
    for obs in online.values():
        for a in ALGOS:
            d = obs["paired"][f"online/{a} - replay/{a}"]["raw_final_return"]
            assert d["ci_low"] <= 0 <= d["ci_high"], f"online {a} differs from its replay"
    seeds = {c["n_seeds"] for obs in online.values() for a, c in obs.items() if a != "paired"}
    gain = [_ci(online[o]["paired"]["online/mlddpg - online/ddpg"]["raw_final_return"])
            for o in ("unrelated", "redundant")]
    pendulum = _json("online/plants/metrics.json")["online"]["Pendulum-v1"]["unrelated"]["paired"]
    _check([
        ("(online.md), 5 seeds, 40K steps)", ["5", "40"], [*seeds, params["train"]["steps"] / 1000]),
        ("(-119 on o_unrelated; offline in the same study -141 to -156)", ["-119", "-141", "-156"],
         [best, max(offline), min(offline)]),
        ("beats online DDPG by +165 [+92, +237] and +340 [+204, +544]",
         ["+165", "+92", "+237", "+340", "+204", "+544"], [*gain[0], *gain[1]]),
        ("(+472 over online DDPG)", ["+472"],
         [pendulum["online/mlddpg - online/ddpg"]["raw_final_return"]["mean"]]),
        ("it needs a longer warm-up than 1,000 steps", ["1,000"], [params["online"]["warmup"]]),
    ])


def test_the_redesign_bullet_is_its_table():
    """"The redesign": redesign.md's before/after table (no machine-readable file holds it):
    every cell's new mean within the earlier code's mean +- k std over its seeds, k the table's."""
    text = (RESULTS / "redesign.md").read_text()
    k = re.search(r"\| after: mean \| within (\d+) std \|", text)
    assert k, "redesign.md's before/after table has changed its header"
    rows = _md_rows(text, "| arm2 |") + _md_rows(text, "| octopus |")
    assert len(rows) == 12
    for r in rows:
        before = re.fullmatch(r"(-?[\d.]+) \+- ([\d.]+) \((\d+)\)", r[4])
        assert before, r
        mean, std = float(before[1]), float(before[2])
        assert abs(float(r[5]) - mean) <= int(k[1]) * std and r[6] == "yes", r
    _check([("the quick pipeline's every cell within the earlier code's mean +- 2 std", ["2"], [int(k[1])])])


def test_docs_fqe_convergence_table_is_its_fits():
    """docs/fqe.md's Convergence table: each row's steps / target_update, largest change,
    converged and median estimate / truth recomputed from its fit's fqe.json."""
    page = (ROOT / "docs" / "fqe.md").read_text()
    fits = sorted((RESULTS / "fqe" / "convergence").glob("*.fqe.json"))
    assert len(fits) == 11
    for path in fits:
        doc = json.loads(path.read_text())
        (group,) = doc["data"]
        pairs = [(s["value"], s["truth"]) for p in doc["policies"] for s in p["seeds"]]
        ratio = float(np.median([v / t for v, t in pairs]))
        row = (f"| {doc['fqe']['steps']:,} / {doc['fqe']['target_update']} | "
               f"{100 * group['convergence']['max_relative_change']:.1f}% | "
               f"{'yes' if doc['converged'] else 'no'} | {ratio:.2f} |")
        assert row in page, f"docs/fqe.md has no row {row} ({path.name})"
