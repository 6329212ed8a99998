import numpy as np
import pytest
import torch

from smelldiff.diffusion.models import V1, V3, V4
from smelldiff.diffusion.release import CheckpointError, load_release, save_release
from smelldiff.diffusion.sampling import ddim_step, ddpm_coefficients, ddpm_step, inpaint, sample_loop, timesteps
from smelldiff.diffusion.schedule import DDPMSchedule


def test_schedule_closed_forms():
    s = DDPMSchedule(64, 1e-4, 0.02)
    betas = np.linspace(1e-4, 0.02, 64)
    np.testing.assert_allclose(s.betas.numpy(), betas)
    ab = np.cumprod(1 - betas)
    np.testing.assert_allclose(s.alphas_cumprod.numpy(), ab)
    prev = np.r_[1.0, ab[:-1]]
    np.testing.assert_allclose(s.posterior_variance.numpy(), np.maximum((1 - prev) / (1 - ab) * betas, 1e-20))
    x0 = torch.randn(5, 32, 2, dtype=torch.float64)
    noise = torch.randn_like(x0)
    t = torch.tensor([0, 5, 20, 40, 63])
    xt = s.q_sample(x0, t, noise)
    np.testing.assert_allclose(s.predict_x0(xt, t, noise), x0, atol=1e-10)
    # the posterior mean of q(x_{t-1} | x_t, x0) in closed form
    a = (1 - s.betas)[t].reshape(-1, 1, 1)
    abt, abp = s.alphas_cumprod[t].reshape(-1, 1, 1), s.alphas_cumprod_prev[t].reshape(-1, 1, 1)
    mean = (abp.sqrt() * s.betas[t].reshape(-1, 1, 1) / (1 - abt)) * x0 + (a.sqrt() * (1 - abp) / (1 - abt)) * xt
    np.testing.assert_allclose(s.posterior_mean(x0, xt, t), mean, atol=1e-12)


def test_ddim_with_all_steps_and_eta_one_matches_ddpm_variance():
    s = DDPMSchedule()
    x, eps = torch.randn(2, 32, 2, dtype=torch.float64), torch.randn(2, 32, 2, dtype=torch.float64)
    _, std_ddpm = ddpm_step(s, x, eps, 30, 29, clip=False)
    _, std_ddim = ddim_step(s, x, eps, 30, 29, eta=1.0, clip=False)
    np.testing.assert_allclose(std_ddim, std_ddpm, rtol=1e-10)
    assert timesteps(64, 8)[0] == 63 and timesteps(64, 8)[-1] == 0 and len(timesteps(64, 8)) == 8
    assert timesteps(64) == list(range(63, -1, -1))


def test_strided_ddpm_uses_the_jump_posterior():
    s = DDPMSchedule()
    ab = s.alphas_cumprod.numpy()
    for t in (63, 30, 1):
        for t_prev in (t - 1, t - 4, -1):
            if t_prev < -1 or (t_prev == -1 and t != 1):
                continue
            _, _, p, q, std = ddpm_coefficients(s, t, t_prev)
            a, a_prev = ab[t], ab[t_prev] if t_prev >= 0 else 1.0
            b = 1 - a / a_prev
            closed = [a_prev**0.5 * b / (1 - a), (a / a_prev) ** 0.5 * (1 - a_prev) / (1 - a)]
            np.testing.assert_allclose([p, q], closed, rtol=1e-10)
            np.testing.assert_allclose(std, ((1 - a_prev) / (1 - a) * b) ** 0.5 if t_prev >= 0 else 0.0, rtol=1e-6)
    with pytest.raises(ValueError, match="earlier t_prev"):
        ddpm_coefficients(s, 10, 12)


@pytest.mark.parametrize(("cls", "hw", "k"), [(V1, (60, 100), 3), (V3, (64, 64), 3), (V4, (60, 100), 4)])
def test_denoisers_shapes_and_sampling(cls, hw, k):
    torch.manual_seed(0)
    m = cls().eval()
    x = torch.randn(3, 32, 2)
    out = m(x, torch.tensor([0, 10, 63]), x[:, 0], x[:, -1], torch.rand(3, k, *hw))
    assert out.shape == (3, 32, 2)
    # a shared map through map_index gives what the map repeated per request gives
    one = torch.rand(1, k, *hw)
    with torch.no_grad():
        shared = m(x, torch.tensor([0, 10, 63]), x[:, 0], x[:, -1], one, torch.zeros(3, dtype=torch.long))
        repeated = m(x, torch.tensor([0, 10, 63]), x[:, 0], x[:, -1], one.expand(3, -1, -1, -1))
    torch.testing.assert_close(shared, repeated)
    start, goal = torch.tensor([[-0.5, 0.2]] * 3), torch.tensor([[0.7, -0.1]] * 3)
    maps = torch.rand(3, k, *hw)
    a = sample_loop(m, DDPMSchedule(), start, goal, maps, 32, torch.Generator().manual_seed(4))
    b = sample_loop(m, DDPMSchedule(), start, goal, maps, 32, torch.Generator().manual_seed(4))
    assert torch.equal(a, b)  # same seed, same samples
    assert torch.equal(a[:, 0], start) and torch.equal(a[:, -1], goal)  # inpainting keeps endpoints exact
    c = sample_loop(m, DDPMSchedule(), start, goal, maps, 32, torch.Generator().manual_seed(4),
                    steps=timesteps(64, 8), step_fn=ddim_step)
    assert torch.equal(c[:, 0], start) and c.shape == a.shape


def test_inpaint_does_not_touch_the_rest():
    x = torch.randn(2, 32, 2)
    y = inpaint(x, torch.zeros(2, 2), torch.ones(2, 2))
    assert torch.equal(y[:, 1:-1], x[:, 1:-1]) and torch.equal(y[:, 0], torch.zeros(2, 2))


def test_release_round_trip_is_identical_and_unpickled(tmp_path):
    torch.manual_seed(1)
    m = V3().eval()
    save_release(tmp_path / "rel", m, "v3", {}, {"diffusion_steps": 64})
    loaded, meta = load_release(tmp_path / "rel")
    x = torch.randn(2, 32, 2)
    args = (x, torch.tensor([3, 40]), x[:, 0], x[:, -1], torch.rand(2, 3, 64, 64))
    with torch.no_grad():
        assert torch.equal(m(*args), loaded(*args))
    assert meta["architecture"] == "v3" and meta["parameters"] == sum(p.numel() for p in m.parameters())
    (tmp_path / "rel" / "weights.safetensors").write_bytes(b"\x00" * 64)
    with pytest.raises(CheckpointError, match="not a readable safetensors file"):
        load_release(tmp_path / "rel")
    with pytest.raises(CheckpointError, match="needs metadata.json"):
        load_release(tmp_path / "nothing")


def test_release_metadata_that_disagrees_with_training_or_weights_is_refused(tmp_path):
    import json

    torch.manual_seed(2)
    save_release(tmp_path / "rel", V1().eval(), "v1", {"horizon": 32}, {"diffusion_steps": 64,
                                                                         "config": {"n_steps": 64,
                                                                                    "network": {"horizon": 32}}})
    meta_path = tmp_path / "rel" / "metadata.json"
    meta = json.loads(meta_path.read_text())
    meta_path.write_text(json.dumps({**meta, "diffusion_steps": 1000}))
    with pytest.raises(CheckpointError, match="diffusion_steps 1000 disagrees"):
        load_release(tmp_path / "rel")
    meta_path.write_text(json.dumps({**meta, "network": {"horizon": 8}, "config": {"n_steps": 64}}))
    with pytest.raises(CheckpointError, match="does not fit the v1 network"):
        load_release(tmp_path / "rel")


def test_release_metadata_beyond_the_caps_is_refused_before_anything_is_built(tmp_path):
    import json

    save_release(tmp_path / "rel", V1().eval(), "v1", {"horizon": 32}, {"diffusion_steps": 64})
    meta_path = tmp_path / "rel" / "metadata.json"
    meta = json.loads(meta_path.read_text())
    for change, field in (({"diffusion_steps": 10**9}, "diffusion_steps"),
                          ({"diffusion_steps": 6.5}, "diffusion_steps"),
                          ({"map_size": [40000, 40000]}, "map_size"),
                          ({"network": {"horizon": 4096}}, "network.horizon"),
                          ({"network": {"channels": 10**6}}, "network.channels"),
                          ({"beta_start": 0.5, "beta_end": 0.1}, "beta_start / beta_end"),
                          ({"map_inputs": ["smell"]}, "map_inputs")):
        meta_path.write_text(json.dumps(meta | change))
        with pytest.raises(CheckpointError, match=f"{field} .* is outside what a release may hold"):
            load_release(tmp_path / "rel")
    for architecture in ([], {"v1": 1}, "v9", None):  # a list once raised TypeError (unhashable)
        meta_path.write_text(json.dumps(meta | {"architecture": architecture}))
        with pytest.raises(CheckpointError, match="unknown architecture"):
            load_release(tmp_path / "rel")
