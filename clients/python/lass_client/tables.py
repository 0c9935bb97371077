"""The service's JSON documents as pandas DataFrames: one row per sample, event, run, sweep row or
study row; what is not a row (units, summaries, the document itself) goes into `df.attrs`."""
import pandas as pd


def flatten(doc, prefix="", out=None):
    """A nested object as one level: `{"settings": {"mode": m}}` -> `{"settings.mode": m}`.
    Lists stay values (a sweep summary's intervals, a run's links)."""
    out = {} if out is None else out
    for key, value in doc.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            flatten(value, name + ".", out)
        else:
            out[name] = value
    return out


def samples_frame(samples, dictionary, run_id):
    """Samples in time order; columns in the telemetry dictionary's order (keys the dictionary
    does not know, if a newer server sends them, after it), `attrs["units"]` and
    `attrs["symbols"]` (the 1972 READO symbol) for every column the dictionary names."""
    present = set()
    for s in samples:
        present.update(s)
    known = [p["key"] for p in dictionary if p["key"] in present]
    columns = known + sorted(present - set(known))
    df = pd.DataFrame.from_records(samples, columns=columns)
    by_key = {p["key"]: p for p in dictionary}
    df.attrs["units"] = {k: by_key[k]["unit"] for k in columns if k in by_key}
    df.attrs["symbols"] = {k: by_key[k]["lass_symbol"] for k in columns if k in by_key}
    df.attrs["run_id"] = run_id
    return df


def events_frame(events, run_id):
    df = pd.DataFrame.from_records(events, columns=["t_s", "kind", "detail"])
    df.attrs["units"] = {"t_s": "s"}
    df.attrs["run_id"] = run_id
    return df


def records_frame(docs, first=()):
    """Documents flattened to one row each, the `first` columns leading."""
    rows = [flatten(d) for d in docs]
    columns = list(first)
    for r in rows:
        columns += [k for k in r if k not in columns]
    return pd.DataFrame.from_records(rows, columns=columns)


def sweep_frame(sweep):
    """A sweep document's rows (`abort_time_s`, `outcome`, ..., `settings.mode`, ...);
    `attrs["summary"]`, `attrs["sweep"]` (the document without its rows), `attrs["id"]`."""
    df = records_frame(sweep.get("rows") or [], first=("abort_time_s", "outcome"))
    df.attrs["summary"] = sweep.get("summary")
    df.attrs["sweep"] = {k: v for k, v in sweep.items() if k != "rows"}
    df.attrs["id"] = sweep.get("id")
    return df


def study_frame(study, rows=None):
    """A study's `lass montecarlo` rows (`rows`, else its document's); each drawn input a column
    named by its JSON pointer (`/scenario/launch/azimuth_deg`), the rest flattened with dots.
    `attrs["summary"]` (with `p_success`), `attrs["by_abort_time"]`, `attrs["study"]` (the
    document's study block), `attrs["id"]`, `attrs["status"]`."""
    document = study.get("document") or {}
    flat = []
    for row in document.get("rows", []) if rows is None else rows:
        row = dict(row)
        inputs = row.pop("inputs", None) or {}
        flat.append({**flatten(row), **inputs})
    columns = ["case"] if flat else []
    for r in flat:
        columns += [k for k in r if k not in columns]
    df = pd.DataFrame.from_records(flat, columns=columns)
    df.attrs["summary"] = document.get("summary")
    df.attrs["by_abort_time"] = document.get("by_abort_time")
    df.attrs["study"] = document.get("study")
    df.attrs["id"] = study.get("id")
    df.attrs["status"] = study.get("status")
    return df
