// anywidget front end of <inloop-tempering>: traits kappa, seed, particles, panels, theme;
// written back: kappa, seed and state ({ kappa, seed }).
import { anywidget } from "./common.mjs";

export default anywidget("inloop-tempering", [
  { trait: "kappa", attr: "kappa", state: "kappa", type: "number" },
  { trait: "seed", attr: "seed", state: "seed", type: "number" },
  { trait: "particles", attr: "particles", type: "number" },
]);
