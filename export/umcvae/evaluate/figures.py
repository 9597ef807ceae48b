"""The paper's three applications as figures under docs/ (Fig. 6, Fig. 5, Table 2)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

from umcvae.evaluate import metrics  # noqa: E402
from umcvae.evaluate.protocol import features_of, real_features  # noqa: E402
from umcvae.evaluate.windows import real_windows  # noqa: E402


VARIABLE_LENGTHS = tuple(range(40, 121, 4))  # the paper's 40..100 in steps of 4, and beyond


def variable_length_point(generator, real, recognizer, joints_fn, length: int, reps: int = 3, seed: int = 5) -> dict:
    """Fig. 6 at one length: accuracy and FID_te of `reps` sample sets (one per test clip, test labels)
    of `length` frames from the model trained on 64 -> {"acc": mean_ci95, "fid_te": mean_ci95}."""
    a_s, f_s = [], []
    for s in range(reps):
        ref = real_features(real, recognizer, joints_fn, s, length, seed, needed=("test",))["test"][1]
        labels = real.action[real.test]
        logits, feats = features_of(generator.generate(labels, length, np.random.default_rng([seed, s, length])),
                                    recognizer, joints_fn)
        a_s.append(metrics.accuracy(logits, labels))
        f_s.append(metrics.frechet_distance(feats, ref))
    return {"acc": metrics.mean_ci95(a_s), "fid_te": metrics.mean_ci95(f_s), "reps": reps}


def plot_variable_length(points: dict, out_png: str) -> dict:
    """points {length: variable_length_point(...)} -> the figure, and its data for metrics.json."""
    lengths = sorted(points)
    acc, fid = [points[n]["acc"] for n in lengths], [points[n]["fid_te"] for n in lengths]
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
    return {"lengths": lengths, "acc": acc, "fid_te": fid, "reps": points[lengths[0]]["reps"], "file": out_png}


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


def augmentation_count(real, num_classes: int, fraction: float = 0.1) -> int:
    """How many generated windows make about `fraction` of the real training set."""
    return max(num_classes, int(round(fraction * len(real.train))))


def augmentation_accuracy(generator, real, joints_fn, num_classes: int, steps: int, with_generated: bool,
                          fraction: float = 0.1, seed: int = 0) -> float:
    """Table 2, one side: test accuracy of a recognizer trained on real data, or on real data plus
    augmentation_count(...) generated windows of labels drawn from the training labels."""
    from umcvae.evaluate.train_recognizer import test_accuracy, train_recognizer
    extra = None
    if with_generated:
        rng = np.random.default_rng(seed)
        labels = rng.choice(real.action[real.train], size=augmentation_count(real, num_classes, fraction))
        extra = (generator.generate(labels, 64, rng), labels)
    model = train_recognizer(real, joints_fn, num_classes, steps=steps, seed=seed, extra=extra, log=lambda *_: None)
    return test_accuracy(model, real, joints_fn)


def plot_augmentation(acc_real: float, acc_aug: float, generated: int, steps: int, out_png: str,
                      fraction: float = 0.1) -> dict:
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
    return {"acc_real_only": acc_real, "acc_real_plus_generated": acc_aug, "generated": generated,
            "steps": steps, "file": out_png}
