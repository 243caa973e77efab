"""The paper's Q-network: shapes and parameter count (section 3.3, Fig. 5).

torch comes in through a fixture, not at collection (see TORCH_TESTS in tests/conftest.py)."""
import pytest


@pytest.fixture
def torch():
    import torch
    return torch


@pytest.fixture
def network():
    from robozoo.agents.dqn import network
    return network


def test_shapes_and_flatten_size(torch, network):
    net = network.QNetwork()
    x = torch.randint(0, 256, (3, 4, 80, 80), dtype=torch.uint8)
    assert net.features(x.float()).shape == (3, network.FLATTEN) == (3, 2048)
    assert net(x).shape == (3, 5)


def test_parameter_count_matches_the_paper_layers(network):
    conv1 = 4 * 16 * 8 * 8 + 16
    conv2 = 16 * 32 * 4 * 4 + 32
    fc = 2048 * 256 + 256
    out = 256 * 5 + 5
    assert network.parameter_count(network.QNetwork()) == conv1 + conv2 + fc + out == 538_165


def test_dueling_head_shapes(torch, network):
    net = network.QNetwork(n_actions=7, dueling=True)
    assert net(torch.zeros(2, 4, 80, 80, dtype=torch.uint8)).shape == (2, 7)


def test_uint8_and_float_inputs_agree(torch, network):
    net = network.QNetwork()
    x = torch.randint(0, 256, (2, 4, 80, 80), dtype=torch.uint8)
    assert torch.allclose(net(x), net(x.float() / 255.0), atol=1e-5)
