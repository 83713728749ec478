"""What tools/gpu_validate.sh's embedded checks share: the CLI's nested --stats
JSON flattened to dotted keys, and PFM images read into numpy arrays."""


def flatten(tree, prefix=''):
    """{'a': {'b': 1}} -> {'a.b': 1}: the keys as design.md names them."""
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(flatten(value, prefix + key + '.'))
        else:
            out[prefix + key] = value
    return out


def read_pfm(path):
    """A colour PFM as an (h, w, 3) float array, rows in file order."""
    import numpy as np
    with open(path, 'rb') as f:
        if f.readline().strip() != b'PF':
            raise ValueError(f"{path}: not a colour PFM")
        width, height = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype='<f4' if scale < 0 else '>f4')
    return data.reshape(height, width, 3)
