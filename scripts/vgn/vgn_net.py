"""VGN's grasp network (Breyer et al., 2020) in PyTorch, written from its published architecture.

The module tree, and so the state_dict keys, equal those of VGN's `ConvNet`
(encoder.conv1..3, decoder.conv1..3, conv_qual, conv_rot, conv_width; each with .weight and
.bias), so a state dict made here loads into VGN and the other way round. Input: a batch of
grids (N, 1, 40, 40, 40) in VGN's convention ((tsdf + 1) / 2, 0 where unobserved). Outputs per
voxel: quality in (0, 1), a unit quaternion (x, y, z, w), and the opening width in voxels.
The C++ forward pass (core/src/vgn_network*.cpp) computes the same function.
"""
import torch
import torch.nn as nn
import torch.nn.functional as F


def _same_conv(c_in, c_out, kernel, stride=1):
    # Odd kernels padded by kernel // 2: stride 1 keeps the size, stride 2 halves it.
    return nn.Conv3d(c_in, c_out, kernel, stride=stride, padding=kernel // 2)


class _Encoder(nn.Module):
    def __init__(self):
        super().__init__()
        self.conv1 = _same_conv(1, 16, 5, stride=2)   # 40 -> 20
        self.conv2 = _same_conv(16, 32, 3, stride=2)  # 20 -> 10
        self.conv3 = _same_conv(32, 64, 3, stride=2)  # 10 -> 5

    def forward(self, x):
        x = F.relu(self.conv1(x))
        x = F.relu(self.conv2(x))
        return F.relu(self.conv3(x))


class _Decoder(nn.Module):
    def __init__(self):
        super().__init__()
        self.conv1 = _same_conv(64, 64, 3)  # at 5
        self.conv2 = _same_conv(64, 32, 3)  # at 10
        self.conv3 = _same_conv(32, 16, 5)  # at 20

    def forward(self, x):
        x = F.relu(self.conv1(x))
        x = F.relu(self.conv2(F.interpolate(x, 10)))  # nearest neighbour, x2
        x = F.relu(self.conv3(F.interpolate(x, 20)))
        return F.interpolate(x, 40)


class ConvNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.encoder = _Encoder()
        self.decoder = _Decoder()
        self.conv_qual = _same_conv(16, 1, 5)
        self.conv_rot = _same_conv(16, 4, 5)
        self.conv_width = _same_conv(16, 1, 5)

    def forward(self, x):
        x = self.decoder(self.encoder(x))
        quality = torch.sigmoid(self.conv_qual(x))
        rotation = F.normalize(self.conv_rot(x), dim=1)
        width = self.conv_width(x)
        return quality, rotation, width


def parameter_count(net):
    return sum(p.numel() for p in net.parameters())
