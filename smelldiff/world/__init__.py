"""Shared geometry: rooms, grids, occupancy, clearance, ray casts, segment checks, paths."""

from smelldiff.world.coverage import serpentine_path
from smelldiff.world.grid import Grid
from smelldiff.world.interpolation import sample_linear
from smelldiff.world.layouts import procedural_room
from smelldiff.world.motion_graph import motion_graph
from smelldiff.world.occupancy import (
    PlanningMaps,
    clearance_map,
    inflate,
    inflation_cells,
    occupancy_2d,
    occupancy_3d,
)
from smelldiff.world.paths import path_length, sample_path
from smelldiff.world.raycast import ray_box_distance
from smelldiff.world.room import (
    Box,
    Opening,
    Room,
    WorldFileError,
    committed_worlds,
    load_room,
    room_from_dict,
)
from smelldiff.world.segments import path_segment_validity, path_valid, segment_valid, segments_valid

__all__ = [
    "Box", "Grid", "Opening", "PlanningMaps", "Room", "WorldFileError", "clearance_map",
    "committed_worlds", "inflate", "inflation_cells", "load_room", "motion_graph", "occupancy_2d",
    "occupancy_3d", "path_length", "path_segment_validity", "path_valid", "procedural_room",
    "ray_box_distance", "room_from_dict", "sample_linear", "sample_path", "segment_valid",
    "segments_valid", "serpentine_path",
]
