#!/usr/bin/env python3
"""Writes the seed files of the importer fuzz targets into fuzz/seeds/import_<format>/: one
small, valid file per format as the readers of src/io/import_*.cpp describe it (12 points on
approach and retract), plus a variant or two. Run once; the outputs are committed."""
import io
import json
import os
import struct
import zipfile

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "seeds")
N = 12


def write(fmt, name, data):
    d = os.path.join(root, "import_" + fmt.replace("-", "_"))
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


heights = [1e-6 - i * 1e-8 for i in range(N)]
forces = [max(0.0, (i - 4) * 1e-10) for i in range(N)]

# afmformats .tab
meta = {"spring constant": 0.05, "sensitivity": 6e-8, "format": "tab"}
tab = "# afmformats 0.18.0\n# BEGIN METADATA\n"
tab += "".join("# " + l + "\n" for l in json.dumps(meta, indent=2).splitlines())
tab += "# END METADATA\n#\n# force\theight (measured)\tsegment\ttime\n"
for i in range(N):
    tab += f"{forces[i]:.6e}\t{heights[i]:.6e}\t{'False' if i < N // 2 else 'True'}\t{i * 1e-3:.3e}\n"
write("tab", "curve.tab", tab)
write("tab", "no_meta.tab", "# force\theight (piezo)\n" + "".join(
    f"{forces[i]}\t{heights[i]}\n" for i in range(N)))

# JPK TEXT EXPORT
txt = "# TEXT EXPORT\n# springConstant: 0.05\n# sensitivity: 6.0E-8\n"
for s, name in enumerate(["extend", "retract"]):
    txt += f"#\n# segmentIndex: {s}\n# segment: {name}\n# columns: height vDeflection seriesTime\n# units: m N s\n"
    for i in range(N // 2):
        j = i + s * (N // 2)
        txt += f"{heights[j]:.6e} {forces[j]:.6e} {j * 1e-3:.3e}\n"
write("jpk-txt", "curve.txt", txt)

# AFM Workshop CSV
ws = "Force-Distance Curve\nDate: 2024-01-01\nLight Lever Gain, mV/nm: 25.0\nForce Constant, nN/nm: 0.05\n\n"
ws += "Extend Z-Sense(nm),Extend Force(nN),Retract Z-Sense(nm),Retract Force(nN)\n"
for i in range(N):
    ws += f"{i * 10.0:.2f},{forces[i] * 1e9:.4f},{(N - i) * 10.0:.2f},{forces[N - 1 - i] * 1e9:.4f}\n"
write("workshop", "curve.csv", ws)
ws_v = ws.replace("Extend Force(nN)", "Extend T-B(V)").replace("Retract Force(nN)", "Retract T-B(V)")
write("workshop", "volts.csv", ws_v)

# NT-MDT Nova text: height [nm], approach DFL [nA], retract DFL [nA], decimal commas
nt = "".join(f"{(N - i) * 10.0:.3f}\t{0.5 + i * 0.1:.3f}\t{0.4 + i * 0.1:.3f}\n".replace(".", ",")
             for i in range(N))
write("ntmdt", "curve.txt", nt)

# plain CSV / TSV
pl = "# spring_constant: 0.05\nheight (um),force_nN,time_s,segment\n"
pl += "".join(f"{heights[i] * 1e6:.5f},{forces[i] * 1e9:.4f},{i * 1e-3:.3e},{0 if i < N // 2 else 1}\n"
              for i in range(N))
write("plain", "curve.csv", pl)
write("plain", "deflection.tsv", "height_nm\tDeflection [nm]\n" + "".join(
    f"{heights[i] * 1e9:.3f}\t{i * 0.5:.2f}\n" for i in range(N)))

# JPK .jpk-force zip
def props(d):
    return "".join(f"{k}={v}\n" for k, v in d.items())

buf = io.BytesIO()
with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
    z.writestr("header.properties", props({"jpk-data-file": "spm-forcefile", "force-scan-series.header.type": "force"}))
    for s, style in enumerate(["extend", "retract"]):
        n = N // 2
        seg = {
            "force-segment-header.num-points": n,
            "force-segment-header.settings.style": style,
            "channel.vDeflection.data.file.name": "channels/vDeflection.dat",
            "channel.vDeflection.data.type": "float-data",
            "channel.vDeflection.conversion-set.conversions.base": "volts",
            "channel.vDeflection.conversion-set.conversion.distance.base-calibration-slot": "volts",
            "channel.vDeflection.conversion-set.conversion.distance.scaling.multiplier": "6.0E-8",
            "channel.vDeflection.conversion-set.conversion.distance.defined": "true",
            "channel.vDeflection.conversion-set.conversion.force.base-calibration-slot": "distance",
            "channel.vDeflection.conversion-set.conversion.force.scaling.multiplier": "0.05",
            "channel.vDeflection.conversion-set.conversion.force.defined": "true",
            "channel.height.data.file.name": "channels/height.dat",
            "channel.height.data.type": "integer-data",
            "channel.height.data.encoder.type": "signedinteger",
            "channel.height.data.encoder.scaling.multiplier": "1.0E-9",
            "channel.height.data.encoder.scaling.offset": "0.0",
            "channel.height.conversion-set.conversions.base": "volts",
        }
        z.writestr(f"segments/{s}/segment-header.properties", props(seg))
        z.writestr(f"segments/{s}/channels/vDeflection.dat",
                   b"".join(struct.pack(">f", 0.01 * (i + s * n)) for i in range(n)))
        z.writestr(f"segments/{s}/channels/height.dat",
                   b"".join(struct.pack(">i", 1000 - 10 * (i + s * n)) for i in range(n)))
write("jpk-force", "curve.jpk-force", buf.getvalue())
