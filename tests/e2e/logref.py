"""Rows of log tables: a shipped JETSPIN log (log_rows, the table under the
'#    nstep' header) and jetspin's own terminal table (jetspin_rows)."""


def log_rows(path):
    header, rows = None, []
    with open(path) as f:
        for line in f:
            s = line.split()
            if line.startswith("#    nstep") or (s and s[0] == "#" and len(s) > 1 and s[1] == "nstep"):
                header = []
                # labels are 20 characters wide after the 10-wide step column
                body = line.rstrip("\n")[10:]
                for k in range(0, len(body), 20):
                    lab = body[k:k + 20].strip()
                    if lab:
                        header.append(lab.split()[0])
                continue
            if header is None or not s or not s[0].isdigit():
                continue
            try:
                vals = [float(v.replace("Infinity", "inf")) for v in s]
            except ValueError:
                continue
            if len(vals) == len(header) + 1:
                rows.append(dict(zip(["nstep"] + header, vals)))
    return rows


def jetspin_rows(path):
    """Rows of the table jetspin's log output writes (its header line starts
    with '#' and names 't[s]'), as dicts keyed by the bare key ('t', 'vn')."""
    header, rows = None, []
    with open(path) as f:
        for line in f:
            w = line.split()
            if line.startswith("#") and "t[s]" in line:
                header = [c.split("[")[0] for c in w[1:]]
            elif header and w and len(w) == len(header) and w[0].isdigit():
                rows.append(dict(zip(header, map(float, w))))
    return rows
