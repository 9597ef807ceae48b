"""The paper's three applications as figures under docs/ (Fig. 6, Fig. 5, Table 2)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

from umcvae.evaluate import metrics  # noqa: E402
from umcvae.evaluate.protocol import features_of, real_features  # noqa: E402
from umcvae.evaluate.windows import real_windows  # noqa: E402


def variable_length(generator, real, recognizer, joints_fn, out_png, lengths=range(40, 121, 4), reps=3, seed=5):
    """Fig. 6: accuracy and FID_te of samples of 40..120 frames from the model trained on 64."""
    acc, fid = [], []
    for length in lengths:
        a_s, f_s = [], []
        for s in range(reps):
            ref = real_features(real, recognizer, joints_fn, s, length, seed, needed=("test",))["test"][1]
            labels = real.action[real.test]
            logits, feats = features_of(generator.generate(labels, length, np.random.default_rng([seed, s, length])),
                                        recognizer, joints_fn)
            a_s.append(metrics.accuracy(logits, labels))
            f_s.append(metrics.frechet_distance(feats, ref))
        acc.append(metrics.mean_ci95(a_s))
        fid.append(metrics.mean_ci95(f_s))
    lengths = list(lengths)
    fig, ax1 = plt.subplots(figsize=(7, 3.6), dpi=120)
    ax1.errorbar(lengths, [a["mean"] * 100 for a in acc], [a["ci95"] * 100 for a in acc], color="tab:blue",
                 marker="o", ms=3, capsize=2, label="accuracy")
    ax1.set_xlabel("generated length (frames at 20 fps); trained on 64")
    ax1.set_ylabel("accuracy %", color="tab:blue")
    ax2 = ax1.twinx()
    ax2.errorbar(lengths, [f["mean"] for f in fid], [f["ci95"] for f in fid], color="tab:red", marker="s", ms=3,
                 capsize=2, label="FID_te")
    ax2.set_ylabel("FID_te", color="tab:red")
    ax1.axvline(64, color="grey", lw=0.8, ls="--")
    ax1.set_title("Variable-length generation (as the paper's Fig. 6)")
    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
    return {"lengths": lengths, "acc": acc, "fid_te": fid, "reps": reps, "file": out_png}


def embed_2d(x: np.ndarray, seed: int = 0) -> tuple[np.ndarray, str]:
    try:
        from sklearn.manifold import TSNE
        return TSNE(n_components=2, init="pca", random_state=seed, perplexity=min(30.0, (len(x) - 1) / 3)).fit_transform(x), "t-SNE"
    except ImportError:  # PCA as the fallback the issue allows
        x = x - x.mean(0)
        _, _, vt = np.linalg.svd(x, full_matrices=False)
        return x @ vt[:2].T, "PCA"


def latent_space(model, real, names, out_png, length=64, seed=0):
    """Fig. 5: z (AAGE mean) before and z' = gamma * z + beta after FiLM, coloured by action."""
    rng = np.random.default_rng(seed)
    poses = torch.from_numpy(real_windows(real.frames, real.clip_start, real.clip_length, real.test, length, rng))
    actions = torch.from_numpy(real.action[real.test])
    with torch.no_grad():
        mu, _ = model.encode(poses, actions)
        gamma, beta = model.modulation(poses, actions)
    z, z_mod = mu.numpy(), (gamma * mu + beta).numpy()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.6), dpi=120)
    method = "PCA"
    for ax, data, title in ((axes[0], z, "z (action-agnostic encoder)"), (axes[1], z_mod, "z' after FiLM")):
        xy, method = embed_2d(data)
        for a, name in enumerate(names):
            m = actions.numpy() == a
            ax.scatter(xy[m, 0], xy[m, 1], s=5, label=name)
        ax.set_title(f"{title}, {method}")
        ax.set_xticks([])
        ax.set_yticks([])
    axes[1].legend(fontsize=6, markerscale=2, loc="best")
    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
    return {"method": method, "file": out_png, "samples": int(len(z))}


def augmentation(generator, real, joints_fn, names, steps, out_png, fraction=0.1, seed=0):
    """Table 2: recognizer on real + ~10% generated vs real only, test accuracy of each."""
    from umcvae.evaluate.train_recognizer import test_accuracy, train_recognizer
    rng = np.random.default_rng(seed)
    n = max(len(names), int(round(fraction * len(real.train))))
    labels = rng.choice(real.action[real.train], size=n)
    generated = generator.generate(labels, 64, rng)
    base = train_recognizer(real, joints_fn, len(names), steps=steps, seed=seed, log=lambda *_: None)
    aug = train_recognizer(real, joints_fn, len(names), steps=steps, seed=seed, extra=(generated, labels),
                           log=lambda *_: None)
    acc_real, acc_aug = test_accuracy(base, real, joints_fn), test_accuracy(aug, real, joints_fn)
    fig, ax = plt.subplots(figsize=(4.5, 3.2), dpi=120)
    ax.bar(["real only", f"real + {fraction:.0%} generated"], [acc_real * 100, acc_aug * 100],
           color=["tab:grey", "tab:green"])
    for i, v in enumerate((acc_real, acc_aug)):
        ax.text(i, v * 100 + 0.5, f"{v * 100:.1f}%", ha="center")
    ax.set_ylim(0, 105)
    ax.set_ylabel("test accuracy %")
    ax.set_title("Data augmentation (as the paper's Table 2)")
    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
    return {"acc_real_only": acc_real, "acc_real_plus_generated": acc_aug, "generated": int(n),
            "steps": steps, "file": out_png}


def all_figures(generator, real, recognizer, joints_fn, names, args, rec_blob, docs="docs") -> dict:
    from umcvae.model import model_from_checkpoint
    os.makedirs(docs, exist_ok=True)
    out = {"variable_length": variable_length(generator, real, recognizer, joints_fn,
                                              os.path.join(docs, "variable_length.png"))}
    model, _ = model_from_checkpoint(args.checkpoint)
    out["latent"] = latent_space(model, real, names, os.path.join(docs, "latent_space.png"))
    out["augmentation"] = augmentation(generator, real, joints_fn, names, args.aug_steps,
                                       os.path.join(docs, "augmentation.png"))
    return out
