"""The mission, the product's main job: leaks and a request in, the robot's arrival out.

World and flow -> the e-nose sweep (and a second look where the evidence is weak) -> zones ->
source-term estimation per zone -> the olfactory graph -> the request grounded to one zone ->
a route to its source -> the route followed in MuJoCo. :class:`~smelldiff.mission.mission.Mission`
(conf/mission/) runs it and times every stage; ``smelldiff mission`` and ``smelldiff locate`` are
its commands. :func:`~smelldiff.mission.peak_graph.peak_scene_graph` builds the paper's graph
(smoothed sweep peaks, no estimation) for the comparisons that need it.
"""
