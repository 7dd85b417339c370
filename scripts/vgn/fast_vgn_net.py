"""VGN's ConvNet computed faster on the CPU, for training: the same parameters (and state dict)
as vgn_net.ConvNet, the same function up to float rounding.

A convolution on a nearest-upsampled grid equals, for each of the 8 parities of the fine output
voxel, a 3x3x3 convolution on the coarse grid whose taps are sums of the original taps: along an
axis, fine tap k (-r..r) at parity s reads coarse offset floor((s + k) / 2). The three
convolutions that follow an upsampling run that way with 8x the output channels, then the outputs
are interleaved (depth to space): 382 M multiply-adds per grid instead of 1.386 G. The folded taps
are a linear function of the original ones, so gradients reach the original parameters. The C++
forward pass (core/src/vgn_network*.cpp) computes it the same way.
"""
import torch
import torch.nn.functional as F

from vgn_net import ConvNet


def _fold_matrix(kernel, dtype):
    """M[s, o + 1, k + r] = 1 where fine tap k at parity s reads coarse offset o."""
    r = kernel // 2
    m = torch.zeros(2, 3, kernel, dtype=dtype)
    for s in range(2):
        for k in range(-r, r + 1):
            m[s, (s + k) // 2 + 1, k + r] = 1.0
    return m


def _folded_conv(x, w, b):
    """conv3d(upsample2(x), w, b, padding=k // 2) computed on x's grid."""
    out_c, in_c = w.shape[0], w.shape[1]
    m = _fold_matrix(w.shape[2], w.dtype)
    # (out, sx, sy, sz, in, ox, oy, oz): output channel index = out * 8 + parity
    folded = torch.einsum("xak,ybl,zcm,niklm->nxyziabc", m, m, m, w)
    folded = folded.reshape(out_c * 8, in_c, 3, 3, 3)
    y = F.conv3d(x, folded, b.repeat_interleave(8), padding=1)
    n, _, d, h, wd = y.shape
    y = y.view(n, out_c, 2, 2, 2, d, h, wd).permute(0, 1, 5, 2, 6, 3, 7, 4)
    return y.reshape(n, out_c, 2 * d, 2 * h, 2 * wd)


def _folded_heads(x, net):
    """The three heads after the last upsampling, as one folded convolution."""
    heads = (net.conv_qual, net.conv_rot, net.conv_width)
    out = _folded_conv(x, torch.cat([h.weight for h in heads]), torch.cat([h.bias for h in heads]))
    return out[:, :1], out[:, 1:5], out[:, 5:6]


def fast_forward(net: ConvNet, x):
    e = net.encoder
    x = F.relu(e.conv1(x))
    x = F.relu(e.conv2(x))
    x = F.relu(e.conv3(x))
    d = net.decoder
    x = F.relu(d.conv1(x))
    x = F.relu(_folded_conv(x, d.conv2.weight, d.conv2.bias))
    x = F.relu(_folded_conv(x, d.conv3.weight, d.conv3.bias))
    quality, rotation, width = _folded_heads(x, net)
    return torch.sigmoid(quality), F.normalize(rotation, dim=1), width
