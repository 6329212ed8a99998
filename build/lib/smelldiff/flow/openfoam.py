"""OpenFOAM reference backend: a 2-D (one cell thick) room case solved by simpleFoam with k-epsilon.

The mesh is made by blockMesh alone: the room is split into blocks along every obstacle and
opening edge and the blocks inside obstacles are left out, so obstacle faces become wall
patches. The steady RANS solve uses SIMPLEC with linearUpwind convection for U, k and epsilon,
inlet turbulence from an intensity and a mixing length, wall functions, and a zero-pressure
outlet. The result is read with foamlib and resampled (nearest cell centre) onto the room grid.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from smelldiff.world.grid import Grid
from smelldiff.world.occupancy import rasterize_boxes
from smelldiff.world.room import Room

OPENFOAM_DIR = "/usr/share/openfoam"
_HEADER = "FoamFile\n{{\n    version 2.0;\n    format ascii;\n    class {cls};\n    object {obj};\n}}\n"


class OpenFOAMError(RuntimeError):
    """OpenFOAM missing, a failed mesh, or a diverged or unconverged solve (with the log's tail)."""


def _tail(path: Path, n: int = 25) -> str:
    if not path.exists():
        return "(no log)"
    return "\n".join(path.read_text(errors="replace").splitlines()[-n:])


@dataclass(frozen=True)
class OpenFOAMSettings:
    turbulence_intensity: float = 0.05
    mixing_length: float = 0.1  # m
    max_iterations: int = 3000
    residual: float = 1e-5
    nu: float = 1.5e-5  # m^2/s


def _lines(room: Room, axis: int) -> np.ndarray:
    """Block boundaries along x (axis 0) or y (axis 1): room ends, box edges, opening span ends."""
    values = [0.0, float(room.size[axis])]
    for box in room.obstacles:
        values += [float(box.min[axis]), float(box.max[axis])]
    for opening in (*room.inlets, *room.outlets):
        if 1 - opening.normal_axis == axis:
            values += list(opening.span)
    return np.unique(np.round(np.clip(values, 0.0, room.size[axis]), 9))


def _block_mesh_dict(room: Room) -> str:
    xs, ys = _lines(room, 0), _lines(room, 1)
    nxl, nyl = len(xs), len(ys)
    dz = room.resolution
    footprints = room.boxes(planar=True)

    def vid(i, j, k):
        return k * nxl * nyl + j * nxl + i

    def solid(i, j):
        if i < 0 or j < 0 or i >= nxl - 1 or j >= nyl - 1:
            return True
        c = np.array([(xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2])
        return any(np.all((c > b[0]) & (c < b[1])) for b in footprints)

    def opening_patch(wall, lo, hi):
        for name, openings in (("inlet", room.inlets), ("outlet", room.outlets)):
            for o in openings:
                if o.wall == wall and o.span[0] - 1e-9 <= lo and hi <= o.span[1] + 1e-9:
                    return name
        return "walls"

    verts = [f"    ({x:.9g} {y:.9g} {z:.9g})" for z in (0.0, dz) for y in ys for x in xs]
    blocks, patches = [], {"inlet": [], "outlet": [], "walls": [], "frontAndBack": []}
    for j in range(nyl - 1):
        for i in range(nxl - 1):
            if solid(i, j):
                continue
            v = [vid(i, j, 0), vid(i + 1, j, 0), vid(i + 1, j + 1, 0), vid(i, j + 1, 0),
                 vid(i, j, 1), vid(i + 1, j, 1), vid(i + 1, j + 1, 1), vid(i, j + 1, 1)]
            cx = max(1, round((xs[i + 1] - xs[i]) / room.resolution))
            cy = max(1, round((ys[j + 1] - ys[j]) / room.resolution))
            blocks.append(f"    hex ({' '.join(map(str, v))}) ({cx} {cy} 1) simpleGrading (1 1 1)")
            sides = {  # side: (neighbour block, face vertices, wall name if on the room boundary)
                "west": ((i - 1, j), (0, 4, 7, 3), i == 0), "east": ((i + 1, j), (1, 2, 6, 5), i == nxl - 2),
                "south": ((i, j - 1), (0, 1, 5, 4), j == 0), "north": ((i, j + 1), (3, 7, 6, 2), j == nyl - 2),
            }
            for wall, ((ni, nj), face, on_boundary) in sides.items():
                if not solid(ni, nj):
                    continue
                lo, hi = ((ys[j], ys[j + 1]) if wall in ("west", "east") else (xs[i], xs[i + 1]))
                name = opening_patch(wall, lo, hi) if on_boundary else "walls"
                patches[name].append("(" + " ".join(str(v[k]) for k in face) + ")")
            patches["frontAndBack"] += ["(" + " ".join(str(v[k]) for k in (0, 3, 2, 1)) + ")",
                                        "(" + " ".join(str(v[k]) for k in (4, 5, 6, 7)) + ")"]
    kinds = {"inlet": "patch", "outlet": "patch", "walls": "wall", "frontAndBack": "empty"}
    boundary = "\n".join(
        f"    {name}\n    {{\n        type {kinds[name]};\n        faces\n        (\n"
        + "\n".join(f"            {f}" for f in faces) + "\n        );\n    }"
        for name, faces in patches.items() if faces)
    return (_HEADER.format(cls="dictionary", obj="blockMeshDict") + "convertToMeters 1;\n"
            f"vertices\n(\n{chr(10).join(verts)}\n);\nblocks\n(\n{chr(10).join(blocks)}\n);\n"
            f"edges\n(\n);\nboundary\n(\n{boundary}\n);\nmergePatchPairs\n(\n);\n")


def _field(name: str, cls: str, dims: str, internal: str, patches: dict[str, str]) -> str:
    body = "\n".join(f"    {p}\n    {{\n{v}\n    }}" for p, v in patches.items())
    return (_HEADER.format(cls=cls, obj=name) + f"dimensions {dims};\ninternalField uniform {internal};\n"
            f"boundaryField\n{{\n{body}\n}}\n")


def _patch(kind: str, value: str | None = None, **entries: str) -> str:
    """One boundary patch entry: ``type kind;``, further ``key value;`` lines, then ``value uniform``."""
    lines = [f"type {kind};", *(f"{k} {v};" for k, v in entries.items())]
    if value is not None:
        lines.append(f"value uniform {value};")
    return "\n".join(f"        {line}" for line in lines)


def write_case(room: Room, speed: float, case: Path, s: OpenFOAMSettings) -> None:
    """Write a complete simpleFoam case for ``room`` with every inlet at ``speed`` m/s."""
    if len({o.wall for o in room.inlets}) != 1:
        raise OpenFOAMError("the OpenFOAM backend supports inlets on one wall (one inlet velocity vector)")
    inward = room.inlets[0].inward_normal() * speed
    k0 = 1.5 * (s.turbulence_intensity * speed) ** 2
    eps0 = 0.09**0.75 * k0**1.5 / s.mixing_length
    for sub in ("0", "constant", "system"):
        (case / sub).mkdir(parents=True, exist_ok=True)
    empty = _patch("empty")
    vec = f"({inward[0]:.9g} {inward[1]:.9g} 0)"
    k0s, eps0s = f"{k0:.9g}", f"{eps0:.9g}"
    files = {
        "system/blockMeshDict": _block_mesh_dict(room),
        "0/U": _field("U", "volVectorField", "[0 1 -1 0 0 0 0]", "(0 0 0)", {
            "inlet": _patch("fixedValue", vec),
            "outlet": _patch("inletOutlet", "(0 0 0)", inletValue="uniform (0 0 0)"),
            "walls": _patch("noSlip"), "frontAndBack": empty}),
        "0/p": _field("p", "volScalarField", "[0 2 -2 0 0 0 0]", "0", {
            "inlet": _patch("zeroGradient"), "outlet": _patch("fixedValue", "0"), "walls": _patch("zeroGradient"),
            "frontAndBack": empty}),
        "0/k": _field("k", "volScalarField", "[0 2 -2 0 0 0 0]", k0s, {
            "inlet": _patch("turbulentIntensityKineticEnergyInlet", k0s, intensity=str(s.turbulence_intensity)),
            "outlet": _patch("inletOutlet", k0s, inletValue=f"uniform {k0s}"),
            "walls": _patch("kqRWallFunction", k0s), "frontAndBack": empty}),
        "0/epsilon": _field("epsilon", "volScalarField", "[0 2 -3 0 0 0 0]", eps0s, {
            "inlet": _patch("turbulentMixingLengthDissipationRateInlet", eps0s, mixingLength=str(s.mixing_length)),
            "outlet": _patch("inletOutlet", eps0s, inletValue=f"uniform {eps0s}"),
            "walls": _patch("epsilonWallFunction", eps0s), "frontAndBack": empty}),
        "0/nut": _field("nut", "volScalarField", "[0 2 -1 0 0 0 0]", "0", {
            "inlet": _patch("calculated", "0"), "outlet": _patch("calculated", "0"),
            "walls": _patch("nutkWallFunction", "0"), "frontAndBack": empty}),
        "constant/transportProperties": _HEADER.format(cls="dictionary", obj="transportProperties")
        + f"transportModel Newtonian;\nnu {s.nu:g};\n",
        "constant/turbulenceProperties": _HEADER.format(cls="dictionary", obj="turbulenceProperties")
        + "simulationType RAS;\nRAS\n{\n    RASModel kEpsilon;\n    turbulence on;\n    printCoeffs off;\n}\n",
        "system/controlDict": _HEADER.format(cls="dictionary", obj="controlDict")
        + f"application simpleFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\nendTime {s.max_iterations};\n"
        "deltaT 1;\nwriteControl timeStep;\nwriteInterval 100000;\npurgeWrite 1;\nwriteFormat ascii;\n"
        "writePrecision 10;\nwriteCompression off;\ntimeFormat general;\ntimePrecision 8;\nrunTimeModifiable false;\n",
        "system/fvSchemes": _HEADER.format(cls="dictionary", obj="fvSchemes")
        + "ddtSchemes\n{\n    default steadyState;\n}\ngradSchemes\n{\n    default Gauss linear;\n}\n"
        "divSchemes\n{\n    default none;\n    div(phi,U) bounded Gauss linearUpwind grad(U);\n"
        "    div(phi,k) bounded Gauss linearUpwind grad(k);\n"
        "    div(phi,epsilon) bounded Gauss linearUpwind grad(epsilon);\n"
        "    div((nuEff*dev2(T(grad(U))))) Gauss linear;\n}\n"
        "laplacianSchemes\n{\n    default Gauss linear corrected;\n}\ninterpolationSchemes\n{\n    default linear;\n}\n"
        "snGradSchemes\n{\n    default corrected;\n}\nwallDist\n{\n    method meshWave;\n}\n",
        "system/fvSolution": _HEADER.format(cls="dictionary", obj="fvSolution")
        + "solvers\n{\n    p\n    {\n        solver GAMG;\n        tolerance 1e-8;\n        relTol 0.05;\n"
        "        smoother GaussSeidel;\n    }\n    \"(U|k|epsilon)\"\n    {\n        solver smoothSolver;\n"
        "        smoother symGaussSeidel;\n        tolerance 1e-9;\n        relTol 0.1;\n    }\n}\n"
        f"SIMPLE\n{{\n    nNonOrthogonalCorrectors 0;\n    consistent yes;\n    residualControl\n    {{\n"
        f"        p {s.residual:g};\n        U {s.residual:g};\n        \"(k|epsilon)\" {s.residual:g};\n    }}\n}}\n"
        "relaxationFactors\n{\n    equations\n    {\n        U 0.9;\n        \".*\" 0.9;\n    }\n}\n",
    }
    for name, text in files.items():
        (case / name).write_text(text)


def _run(cmd: list[str], case: Path, log_name: str) -> Path:
    log = case / log_name
    env = {**os.environ, "WM_PROJECT_DIR": os.environ.get("WM_PROJECT_DIR", OPENFOAM_DIR)}
    with log.open("w") as fh:
        proc = subprocess.run([*cmd, "-case", str(case)], stdout=fh, stderr=subprocess.STDOUT, env=env)
    text = log.read_text(errors="replace")
    if proc.returncode != 0 or "FOAM FATAL" in text:
        raise OpenFOAMError(f"{cmd[0]} failed (exit {proc.returncode}) in {case}; log tail:\n{_tail(log)}")
    return log


def solve_openfoam(room: Room, speed: float, settings: OpenFOAMSettings = OpenFOAMSettings(),
                   keep_case: Path | None = None) -> tuple[np.ndarray, dict]:
    """Solve the room with simpleFoam and resample the velocity onto the room's 2-D grid.

    Returns
    -------
    velocity : (ny, nx, 2) m/s at the room's cell centres (0 inside obstacles)
    info : {"iterations", "converged", "residuals" (last initial residuals), "log": log tail}
    """
    if not speed > 0:
        raise OpenFOAMError(f"inlet speed must be > 0 m/s, got {speed}")
    for tool in ("blockMesh", "simpleFoam", "postProcess"):
        if shutil.which(tool) is None:
            raise OpenFOAMError(f"OpenFOAM's {tool} is not on PATH: install it "
                                "(Debian: apt-get install -y openfoam)")
    from foamlib import FoamCase

    tmp = None
    if keep_case is None:
        tmp = tempfile.TemporaryDirectory(prefix="smelldiff-foam-")
        case = Path(tmp.name)
    else:
        case = Path(keep_case)
        case.mkdir(parents=True, exist_ok=True)
    try:
        write_case(room, speed, case, settings)
        _run(["blockMesh"], case, "log.blockMesh")
        log = _run(["simpleFoam"], case, "log.simpleFoam")
        text = log.read_text(errors="replace")
        converged = "SIMPLE solution converged" in text
        if not converged:
            raise OpenFOAMError(f"simpleFoam did not converge to {settings.residual:g} in "
                                f"{settings.max_iterations} iterations; log tail:\n{_tail(log)}")
        _run(["postProcess", "-func", "writeCellCentres", "-latestTime"], case, "log.postProcess")
        latest = FoamCase(case)[-1]
        u = np.asarray(latest["U"].internal_field, dtype=float)
        centres = np.asarray(latest["C"].internal_field, dtype=float)
        iterations = int(float(latest.name))
    finally:
        if tmp is not None:
            tmp.cleanup()
    grid = Grid.for_extent(tuple(room.size[:2]), room.resolution)
    solid = rasterize_boxes(room.boxes(planar=True), grid)
    dist, idx = cKDTree(centres[:, :2]).query(grid.cell_centres().reshape(-1, 2))
    velocity = u[idx, :2].reshape(grid.shape + (2,))
    velocity[solid] = 0.0
    info = {"iterations": iterations, "converged": converged,
            "max_resample_distance": float(dist[~solid.ravel()].max())}
    return velocity, info
