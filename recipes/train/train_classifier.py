#!/usr/bin/python3
"""Trains ttool's tool-head classifier on the ImageFolder set that `ttool render` writes.

Run through `ttool train` (tools/ttool/train_command.cpp), or directly with Debian's Python:

  /usr/bin/python3 recipes/train/train_classifier.py train --data OUT --library L --out MODEL_DIR
  /usr/bin/python3 recipes/train/train_classifier.py predict --model MODEL_DIR IMAGE...

Files written and their formats: docs/classifier.md. The C++ runtime (ttool::track::ToolClassifier)
reads model.onnx, labels.txt and classifier.json and repeats the preprocessing of `preprocess()`.
"""

import argparse
import hashlib
import json
import math
import os
import random
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
import torchvision
import torchvision.transforms as T
from PIL import Image, ImageDraw, ImageFont

IMAGENET_MEAN = [0.485, 0.456, 0.406]
IMAGENET_STD = [0.229, 0.224, 0.225]
IMAGE_EXTENSIONS = (".jpg", ".jpeg", ".png")
FORMAT_VERSION = 1


class UserError(Exception):
    """One sentence for the user: which file or option is wrong and how to fix it."""


# ---------------------------------------------------------------------------------------------
# Networks


class BasicBlock(nn.Module):
    def __init__(self, cin, cout, stride):
        super().__init__()
        self.conv1 = nn.Conv2d(cin, cout, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(cout)
        self.conv2 = nn.Conv2d(cout, cout, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(cout)
        self.shortcut = None
        if stride != 1 or cin != cout:
            self.shortcut = nn.Sequential(nn.Conv2d(cin, cout, 1, stride, bias=False), nn.BatchNorm2d(cout))

    def forward(self, x):
        y = F.relu(self.bn1(self.conv1(x)))
        y = self.bn2(self.conv2(y))
        return F.relu(y + (x if self.shortcut is None else self.shortcut(x)))


class SmallResNet(nn.Module):
    """A ResNet sized for a shared 2-core CPU: four stages of one basic block each.

    With width 16 (the default) it has 0.31 M parameters and costs about 15 MFLOP at 96x96 (width
    32: 1.2 M, about 60 MFLOP): on this shared 2-core machine a batch of 64 trains in about 3 s
    at width 16 and 8 s at width 32, and one frame classifies in a few milliseconds.
    """

    def __init__(self, classes, width=16):
        super().__init__()
        w = width
        self.stem = nn.Sequential(nn.Conv2d(3, w, 3, 2, 1, bias=False), nn.BatchNorm2d(w), nn.ReLU(inplace=True))
        self.stages = nn.Sequential(BasicBlock(w, w, 1), BasicBlock(w, 2 * w, 2), BasicBlock(2 * w, 4 * w, 2),
                                    BasicBlock(4 * w, 8 * w, 2))
        self.fc = nn.Linear(8 * w, classes)

    def forward(self, x):
        x = self.stages(self.stem(x))
        return self.fc(torch.flatten(F.adaptive_avg_pool2d(x, 1), 1))


def build_network(arch, classes, width):
    if arch == "small_resnet":
        return SmallResNet(classes, width)
    if arch == "resnet18":
        return torchvision.models.resnet18(weights=None, num_classes=classes)
    if arch == "efficientnet_v2_s":  # the TTool paper's network; needs --weights to be worth its cost
        return torchvision.models.efficientnet_v2_s(weights=None, num_classes=classes)
    raise UserError(f"--arch {arch} is unknown; use small_resnet, resnet18 or efficientnet_v2_s.")


class WithSoftmax(nn.Module):
    """The exported graph ends in softmax, so every runtime reads probabilities directly."""

    def __init__(self, net):
        super().__init__()
        self.net = net

    def forward(self, x):
        return F.softmax(self.net(x), dim=1)


def load_transfer_weights(net, path):
    """Copies every tensor of `path` whose name and shape match: the classifier head of an
    ImageNet checkpoint (1000 classes) is skipped and stays freshly initialised."""
    if not os.path.isfile(path):
        raise UserError(f"--weights {path} does not exist; give a PyTorch state_dict file (.pth) for --arch.")
    try:
        state = torch.load(path, map_location="cpu")
    except Exception as e:  # torch raises many types for a file that is not a checkpoint
        raise UserError(f"--weights {path} is not a PyTorch checkpoint ({type(e).__name__}); give a state_dict .pth file.")
    if isinstance(state, dict) and "state_dict" in state:
        state = state["state_dict"]
    own = net.state_dict()
    matched = {k: v for k, v in state.items() if k in own and own[k].shape == v.shape}
    if not matched:
        raise UserError(f"--weights {path} shares no tensor with --arch; give weights of the same architecture.")
    own.update(matched)
    net.load_state_dict(own)
    return len(matched), len(own)


# ---------------------------------------------------------------------------------------------
# Data


def classifier_square(image, crop):
    """The square the network sees, exactly as the C++ runtime takes it: a frame of the camera's
    size, or of its aspect at another resolution (the region scaled with it), is cut to the render
    recipe's crop (`crop`: {"frame": [W, H], "region": [x, y, side, side]}); any other image is
    taken to be that crop already, and its centre square is used ("centre_square": a 1280x720
    frame becomes its 720x720 centre, the default recipe's crop)."""
    w, h = image.size
    fw, fh = crop["frame"] if isinstance(crop, dict) else (0, 0)
    sx, sy = (w / fw, h / fh) if fw else (0.0, 0.0)
    if fw and abs(sx - sy) <= 0.01 * sx:  # the camera's frame, or the same view at another resolution
        x, y, region_side, _ = crop["region"]
        side = min(int(math.floor(region_side * min(sx, sy) + 0.5)), w, h)
        x0 = min(int(math.floor(x * sx + 0.5)), w - side)
        y0 = min(int(math.floor(y * sy + 0.5)), h - side)
    else:
        side = min(w, h)
        x0, y0 = (w - side) // 2, (h - side) // 2
    return image.crop((x0, y0, x0 + side, y0 + side)), side


def parse_crop(frame, region):
    """--frame WxH and --crop X,Y,SIDE,SIDE -> the classifier.json "crop" value."""
    if not frame and not region:
        return "centre_square"
    if not (frame and region):
        raise UserError("--frame and --crop go together: give the camera's frame size and the render recipe's "
                        "output.crop, e.g. --frame 1280x720 --crop 400,240,480,480.")
    try:
        fw, fh = (int(v) for v in frame.lower().split("x"))
        x, y, w, h = (int(v) for v in region.split(","))
    except ValueError:
        raise UserError(f"--frame {frame} --crop {region} is not WxH and X,Y,W,H in pixels; "
                        "give e.g. --frame 1280x720 --crop 400,240,480,480.") from None
    if w != h or w <= 0 or x < 0 or y < 0 or x + w > fw or y + h > fh:
        raise UserError(f"--crop {region} is not a square inside the {fw}x{fh} frame; give the render recipe's "
                        "output.crop, whose sides are equal.")
    return {"frame": [fw, fh], "region": [x, y, w, h]}


def network_square(image, size, crop):
    """classifier_square(), resized to size x size with an area filter: the pixels the network sees."""
    image, side = classifier_square(image, crop)
    return image if side == size else image.resize((size, size), Image.BOX)


def preprocess(image, size, crop="centre_square"):
    """PIL RGB image -> normalised 3xHxW float tensor, exactly as the C++ runtime does it:
    network_square(), ImageNet mean and std."""
    image = network_square(image, size, crop)
    x = torch.from_numpy(np.asarray(image, dtype=np.float32).copy()).permute(2, 0, 1) / 255.0
    return T.functional.normalize(x, IMAGENET_MEAN, IMAGENET_STD)


def list_images(folder):
    return sorted(f for f in os.listdir(folder) if f.lower().endswith(IMAGE_EXTENSIONS))


def find_classify_root(data):
    for candidate in (os.path.join(data, "classify"), data):
        if os.path.isdir(os.path.join(candidate, "train")):
            return candidate
    raise UserError(f"--data {data} has no classify/train/ folder; give the OUT folder of `ttool render` with a classifier recipe.")


def library_ids(library):
    index = os.path.join(library, "library.json")
    if not os.path.isfile(index):
        raise UserError(f"--library {library} has no library.json; give a tool library folder (docs/formats/library.md).")
    with open(index) as f:
        return sorted(t["id"] for t in json.load(f)["tools"])


def scene_of(file_name):
    return file_name.split("_")[0]


def collect_samples(root, library):
    """Returns (classes, train, val); train/val are lists of (path, class index, scene).

    Validation is split by scene, never by frame: neighbouring frames of a scene share lighting
    and props, so a frame split leaks (TTool's 93% was measured that way). The renderer's own
    train/val folders are split by scene already; without a val folder the scenes of train/ are
    split here, one in ten, by a hash of the scene id."""
    train_dir = os.path.join(root, "train")
    classes = sorted(d for d in os.listdir(train_dir) if os.path.isdir(os.path.join(train_dir, d)))
    if len(classes) < 2:
        raise UserError(f"{train_dir} has {len(classes)} class folder(s); a classifier needs at least 2 tools, so render more tools.")
    known = set(library_ids(library))
    unknown = [c for c in classes if c not in known]
    if unknown:
        raise UserError(f"{train_dir}/{unknown[0]} is not a tool of --library {library}; render the set from this library or give the library it came from.")
    index = {c: i for i, c in enumerate(classes)}
    train = []
    for c in classes:
        files = list_images(os.path.join(train_dir, c))
        if not files:
            raise UserError(f"{os.path.join(train_dir, c)} has no images; render more images or delete the empty folder.")
        train += [(os.path.join(train_dir, c, f), index[c], scene_of(f)) for f in files]
    val = []
    val_dir = os.path.join(root, "val")
    if os.path.isdir(val_dir):
        for c in sorted(os.listdir(val_dir)):
            if not os.path.isdir(os.path.join(val_dir, c)):
                continue
            if c not in index:
                raise UserError(f"{val_dir}/{c} has no training folder in {train_dir}; render a set where every tool has training images.")
            val += [(os.path.join(val_dir, c, f), index[c], scene_of(f)) for f in list_images(os.path.join(val_dir, c))]
    if not val:
        def held_out(scene):
            return int(hashlib.sha256(scene.encode()).hexdigest(), 16) % 10 == 0
        scenes = sorted({s for _, _, s in train})
        if len(scenes) >= 2 and any(held_out(s) for s in scenes):
            val = [t for t in train if held_out(t[2])]
            train = [t for t in train if not held_out(t[2])]
    return classes, train, val


def load_pixels(samples, size, crop):
    """Decodes every image once, cut as the runtime cuts it and at the network size, as uint8
    (augmentations run on these). Renders are the recipe's crop already and are taken whole."""
    out = torch.empty((len(samples), 3, size, size), dtype=torch.uint8)
    for i, (path, _, _) in enumerate(samples):
        with Image.open(path) as im:
            im = network_square(im.convert("RGB"), size, crop)
            out[i] = torch.from_numpy(np.asarray(im).copy()).permute(2, 0, 1)
    return out


class BatchAugmentation:
    """The paper's augmentations, drawn per image but applied to a whole batch at once (per-image
    torchvision transforms cost ten times the network on this CPU): rotation +-12 deg (one affine
    resampling, which can also zoom and shift, off by default: with the camera fixed on the tool
    the head's image size and place tell sizes apart), horizontal flip, brightness,
    contrast and saturation +-25 %, and a hue shift of +-0.04 of the circle (a rotation about
    the grey axis in YIQ, the linear form of a hue shift). Only horizontal flips: the onboard
    camera always sees the tool head in the lower half of the frame, so a vertical flip would
    teach a view that never occurs. The renderer already randomises lighting, finish, timber,
    clutter, blur, noise and JPEG per image."""

    def __init__(self, generator, max_zoom=1.0, max_shift=0.0):
        self.g = generator
        self.max_zoom = max_zoom
        self.max_shift = max_shift
        rgb_to_yiq = torch.tensor([[0.299, 0.587, 0.114], [0.596, -0.274, -0.322], [0.211, -0.523, 0.312]])
        self.rgb_to_yiq = rgb_to_yiq
        self.yiq_to_rgb = torch.linalg.inv(rgb_to_yiq)

    def uniform(self, n, lo, hi):
        return lo + (hi - lo) * torch.rand(n, generator=self.g)

    def __call__(self, batch_uint8):
        x = batch_uint8.float() / 255.0
        n = x.shape[0]
        angle = self.uniform(n, -12.0, 12.0) * (np.pi / 180.0)
        zoom = self.uniform(n, 1.0, self.max_zoom)
        flip = torch.where(torch.rand(n, generator=self.g) < 0.5, -1.0, 1.0)
        shift = self.uniform(2 * n, -self.max_shift, self.max_shift).view(n, 2)
        cos, sin = torch.cos(angle) / zoom, torch.sin(angle) / zoom
        theta = torch.stack([torch.stack([cos * flip, -sin, shift[:, 0]], 1),
                             torch.stack([sin * flip, cos, shift[:, 1]], 1)], 1)
        grid = F.affine_grid(theta, list(x.shape), align_corners=False)
        x = F.grid_sample(x, grid, mode="bilinear", padding_mode="reflection", align_corners=False)
        brightness = self.uniform(n, 0.75, 1.25).view(n, 1, 1, 1)
        contrast = self.uniform(n, 0.75, 1.25).view(n, 1, 1, 1)
        saturation = self.uniform(n, 0.75, 1.25).view(n, 1, 1, 1)
        x = x * brightness
        grey = (0.299 * x[:, 0] + 0.587 * x[:, 1] + 0.114 * x[:, 2]).unsqueeze(1)
        x = (x - grey.mean((2, 3), keepdim=True)) * contrast + grey.mean((2, 3), keepdim=True)
        grey = (0.299 * x[:, 0] + 0.587 * x[:, 1] + 0.114 * x[:, 2]).unsqueeze(1)
        x = (x - grey) * saturation + grey
        hue = self.uniform(n, -0.04, 0.04) * (2.0 * np.pi)
        c, s_ = torch.cos(hue), torch.sin(hue)
        one, zero = torch.ones(n), torch.zeros(n)
        rot = torch.stack([torch.stack([one, zero, zero], 1), torch.stack([zero, c, -s_], 1),
                           torch.stack([zero, s_, c], 1)], 1)
        m = self.yiq_to_rgb.unsqueeze(0) @ rot @ self.rgb_to_yiq.unsqueeze(0)
        x = torch.einsum("nij,njhw->nihw", m, x)
        return x.clamp(0.0, 1.0)


def normalise(batch_uint8):
    return normalise_float(batch_uint8.float() / 255.0)


def normalise_float(x):
    mean = torch.tensor(IMAGENET_MEAN).view(1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD).view(1, 3, 1, 1)
    return (x - mean) / std


# ---------------------------------------------------------------------------------------------
# Training and reports


def evaluate(net, pixels, labels, classes, batch):
    net.eval()
    n = len(classes)
    confusion = np.zeros((n, n), dtype=np.int64)
    top3 = 0
    with torch.no_grad():
        for s in range(0, len(labels), batch):
            logits = net(normalise(pixels[s:s + batch]))
            truth = labels[s:s + batch]
            pred = logits.argmax(1)
            for t, p in zip(truth.tolist(), pred.tolist()):
                confusion[t, p] += 1
            k = min(3, n)
            top3 += (logits.topk(k, 1).indices == truth.view(-1, 1)).any(1).sum().item()
    total = max(1, int(confusion.sum()))
    return {"top1": float(np.trace(confusion)) / total, "top3": top3 / total, "confusion": confusion}


def write_confusion_png(path, confusion, classes, title):
    """Rows: the true tool, columns: the prediction; each cell shaded by the row's fraction."""
    n = len(classes)
    font = ImageFont.load_default()
    cell, label_w, top = 34, 8 * max(len(c) for c in classes) + 16, 40
    img = Image.new("RGB", (label_w + n * cell + 10, top + n * cell + label_w), "white")
    d = ImageDraw.Draw(img)
    d.text((6, 6), title, fill="black", font=font)
    for r in range(n):
        total = max(1, confusion[r].sum())
        d.text((4, top + r * cell + cell // 2 - 5), classes[r], fill="black", font=font)
        for c in range(n):
            frac = confusion[r, c] / total
            shade = int(255 * (1 - frac))
            colour = (shade, shade, 255) if r == c else (255, shade, shade)
            x0, y0 = label_w + c * cell, top + r * cell
            d.rectangle([x0, y0, x0 + cell - 1, y0 + cell - 1], fill=colour, outline=(200, 200, 200))
            if confusion[r, c]:
                d.text((x0 + 4, y0 + cell // 2 - 5), str(int(confusion[r, c])), fill="black" if frac < 0.6 else "white", font=font)
    # Column labels, written horizontally into a strip and rotated.
    strip = Image.new("RGB", (label_w, n * cell), "white")
    ds = ImageDraw.Draw(strip)
    for c in range(n):
        ds.text((4, c * cell + cell // 2 - 5), classes[c], fill="black", font=font)
    img.paste(strip.rotate(90, expand=True), (label_w, top + n * cell))
    img.save(path + ".tmp.png")
    os.replace(path + ".tmp.png", path)


def write_text_atomic(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def seed_everything(seed):
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)
    torch.use_deterministic_algorithms(True)


def train(args):
    if args.epochs < 1:
        raise UserError(f"--epochs {args.epochs} is below 1; give at least one epoch.")
    if not 32 <= args.size <= 512:
        raise UserError(f"--size {args.size} is outside 32..512; give the network input side in pixels, e.g. 96.")
    if not 1.0 <= args.zoom <= 2.0:
        raise UserError(f"--zoom {args.zoom} is outside 1..2; give the largest zoom of the augmentation, e.g. 1.1 (1: none).")
    if not 0.0 <= args.shift <= 0.5:
        raise UserError(f"--shift {args.shift} is outside 0..0.5; give the largest shift as a fraction of the half side, e.g. 0.06 (0: none).")
    crop = parse_crop(args.frame, args.crop)
    seed_everything(args.seed)
    torch.set_num_threads(args.threads)
    root = find_classify_root(args.data)
    classes, train_samples, val_samples = collect_samples(root, args.library)
    os.makedirs(args.out, exist_ok=True)

    started = time.time()
    train_pixels = load_pixels(train_samples, args.size, crop)
    train_labels = torch.tensor([s[1] for s in train_samples])
    val_pixels = load_pixels(val_samples, args.size, crop) if val_samples else None
    val_labels = torch.tensor([s[1] for s in val_samples]) if val_samples else None
    net = build_network(args.arch, len(classes), args.width)
    transfer = None
    if args.weights:
        transfer = load_transfer_weights(net, args.weights)
    params = sum(p.numel() for p in net.parameters())
    print(f"train: {len(classes)} classes, {len(train_samples)} training and {len(val_samples)} validation images "
          f"(split by scene), {args.arch} {params / 1e6:.2f} M parameters at {args.size}x{args.size}", flush=True)

    steps_per_epoch = (len(train_samples) + args.batch - 1) // args.batch
    opt = torch.optim.AdamW(net.parameters(), lr=args.lr, weight_decay=5e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, epochs=args.epochs, steps_per_epoch=steps_per_epoch)
    generator = torch.Generator().manual_seed(args.seed)
    augment = BatchAugmentation(torch.Generator().manual_seed(args.seed + 1), args.zoom, args.shift)
    log_lines = []
    best = None
    for epoch in range(1, args.epochs + 1):
        net.train()
        order = torch.randperm(len(train_samples), generator=generator)
        loss_sum, correct = 0.0, 0
        t0 = time.time()
        for s in range(0, len(order), args.batch):
            idx = order[s:s + args.batch]
            logits = net(normalise_float(augment(train_pixels[idx])))
            loss = F.cross_entropy(logits, train_labels[idx], label_smoothing=0.05)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            loss_sum += loss.item() * len(idx)
            correct += (logits.argmax(1) == train_labels[idx]).sum().item()
        entry = {"epoch": epoch, "train_loss": loss_sum / len(order), "train_top1": correct / len(order),
                 "epoch_seconds": round(time.time() - t0, 2)}
        if val_pixels is not None:
            result = evaluate(net, val_pixels, val_labels, classes, args.batch)
            entry.update({"val_top1": result["top1"], "val_top3": result["top3"]})
            # The kept model is the epoch with the best validation accuracy (ties: the later one).
            if best is None or result["top1"] >= best[0]:
                best = (result["top1"], epoch, {k: v.clone() for k, v in net.state_dict().items()})
        log_lines.append(json.dumps(entry))
        print(f"epoch {epoch}/{args.epochs}: loss {entry['train_loss']:.4f}, train top-1 {entry['train_top1']:.3f}"
              + (f", val top-1 {entry['val_top1']:.3f}" if "val_top1" in entry else "")
              + f", {entry['epoch_seconds']:.1f} s", flush=True)
    if best is not None:
        net.load_state_dict(best[2])
    training_seconds = time.time() - started
    net.eval()

    if val_pixels is not None:
        final = evaluate(net, val_pixels, val_labels, classes, args.batch)
        eval_name = "validation"
    else:  # no held-out scene: the report says so rather than pretending
        final = evaluate(net, train_pixels, train_labels, classes, args.batch)
        eval_name = "training (no validation scene)"
    confusion = final["confusion"]
    per_class = {c: {"images": int(confusion[i].sum()),
                     "accuracy": float(confusion[i, i]) / max(1, int(confusion[i].sum()))} for i, c in enumerate(classes)}

    onnx_path = os.path.join(args.out, "model.onnx")
    dummy = torch.zeros(1, 3, args.size, args.size)
    torch.onnx.export(WithSoftmax(net), dummy, onnx_path + ".tmp", input_names=["image"], output_names=["probabilities"],
                      opset_version=11, do_constant_folding=True)
    os.replace(onnx_path + ".tmp", onnx_path)
    torch.save({"arch": args.arch, "width": args.width, "classes": classes, "size": args.size,
                "state_dict": net.state_dict()}, os.path.join(args.out, "model.pt.tmp"))
    os.replace(os.path.join(args.out, "model.pt.tmp"), os.path.join(args.out, "model.pt"))
    write_text_atomic(os.path.join(args.out, "labels.txt"), "".join(c + "\n" for c in classes))
    meta = {"format_version": FORMAT_VERSION, "arch": args.arch, "width": args.width, "input_size": args.size,
            "channel_order": "RGB", "crop": crop, "flip_average": True, "resize": "area", "mean": IMAGENET_MEAN,
            "std": IMAGENET_STD, "output": "softmax", "labels": "labels.txt", "model": "model.onnx"}
    write_text_atomic(os.path.join(args.out, "classifier.json"), json.dumps(meta, indent=2) + "\n")
    write_text_atomic(os.path.join(args.out, "train_log.jsonl"), "".join(line + "\n" for line in log_lines))
    report = {"evaluated_on": eval_name, "images": int(confusion.sum()), "top1": final["top1"], "top3": final["top3"],
              "best_epoch": best[1] if best else args.epochs, "training_seconds": round(training_seconds, 1),
              "train_images": len(train_samples), "val_images": len(val_samples), "parameters": params,
              "seed": args.seed, "augmentation": {"zoom": args.zoom, "shift": args.shift}, "transfer_tensors": list(transfer) if transfer else None,
              "per_class": per_class, "confusion": confusion.tolist(), "classes": classes}
    write_text_atomic(os.path.join(args.out, "per_class_accuracy.json"), json.dumps(report, indent=2) + "\n")
    write_confusion_png(os.path.join(args.out, "confusion.png"), confusion, classes,
                        f"{eval_name}: top-1 {100 * final['top1']:.1f}% of {int(confusion.sum())} images")
    print(f"done: {eval_name} top-1 {100 * final['top1']:.1f}%, top-3 {100 * final['top3']:.1f}%, "
          f"{training_seconds:.0f} s; wrote {args.out}", flush=True)


def load_trained(model_dir):
    path = os.path.join(model_dir, "model.pt")
    if not os.path.isfile(path):
        raise UserError(f"--model {model_dir} has no model.pt; give the --out folder of `ttool train`.")
    ckpt = torch.load(path, map_location="cpu")
    net = build_network(ckpt["arch"], len(ckpt["classes"]), ckpt["width"])
    net.load_state_dict(ckpt["state_dict"])
    net.eval()
    return net, ckpt


def predict(args):
    """Prints one JSON line per image, {"image", "probabilities": [...]} in labels.txt order, from
    the PyTorch weights (not the ONNX file): the reference the C++ runtime is tested against."""
    torch.set_num_threads(1)
    net, ckpt = load_trained(args.model)
    # The crop the runtime applies is classifier.json's, so the reference reads the same file.
    meta_path = os.path.join(args.model, "classifier.json")
    meta = {}
    if os.path.isfile(meta_path):
        with open(meta_path) as f:
            meta = json.load(f)
    crop, flip_average = meta.get("crop", "centre_square"), meta.get("flip_average", False)
    for path in args.images:
        with Image.open(path) as im:
            x = preprocess(im.convert("RGB"), ckpt["size"], crop).unsqueeze(0)
        with torch.no_grad():
            p = F.softmax(net(x), dim=1)[0].double()
            if flip_average:
                p = 0.5 * (p + F.softmax(net(torch.flip(x, [3])), dim=1)[0].double())
            p = p.tolist()
        print(json.dumps({"image": path, "probabilities": p}))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="train a classifier on a `ttool render` ImageFolder set")
    t.add_argument("--data", required=True, help="OUT of `ttool render` (or its classify/ folder)")
    t.add_argument("--library", required=True, help="the tool library the set was rendered from")
    t.add_argument("--out", required=True, help="folder for model.onnx, labels.txt, reports")
    t.add_argument("--epochs", type=int, default=20)
    t.add_argument("--size", type=int, default=96, help="network input side, px")
    t.add_argument("--seed", type=int, default=1)
    t.add_argument("--weights", default="", help="PyTorch state_dict for transfer learning (matching tensors are copied)")
    t.add_argument("--arch", default="small_resnet", help="small_resnet (default), resnet18, efficientnet_v2_s")
    t.add_argument("--width", type=int, default=16, help="small_resnet's first-stage channels")
    t.add_argument("--batch", type=int, default=64)
    t.add_argument("--lr", type=float, default=3e-3)
    t.add_argument("--zoom", type=float, default=1.0, help="largest zoom of the augmentation (1: none)")
    t.add_argument("--shift", type=float, default=0.0, help="largest shift of the augmentation, fraction of the half side")
    t.add_argument("--threads", type=int, default=2)
    t.add_argument("--frame", default="", help="the camera's frame size WxH, with --crop")
    t.add_argument("--crop", default="", help="the render recipe's output.crop X,Y,W,H: frames of --frame size are cut to it")
    p = sub.add_parser("predict", help="probabilities of images from a trained model's PyTorch weights")
    p.add_argument("--model", required=True)
    p.add_argument("images", nargs="+")
    args = parser.parse_args(argv)
    try:
        (train if args.command == "train" else predict)(args)
    except UserError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
