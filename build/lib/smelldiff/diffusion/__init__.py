"""Diffusion planner training side: schedule, denoisers, sampler, guidance, Lightning module, releases."""
