"""The main job (`make demo`): run the examples on the built FMUs and summarise."""
import own_loop

if __name__ == "__main__":
    rows = own_loop.run()
    print("AttitudeDetermination FMU in a plain fmpy loop, one 51.6 deg orbit, 5 % x scale error:")
    print(f"{'t [s]':>8} {'u [deg]':>8} {'sep-yaw err [deg]':>18} {'TRIAD err [deg]':>16}")
    for t, u, e_sep, e_triad in rows[::8]:
        print(f"{t:8.0f} {u:8.1f} {e_sep:18.4f} {e_triad:16.4f}")
    print(f"max |error|: separate-yaw {max(abs(r[2]) for r in rows):.4f} deg, "
          f"TRIAD {max(abs(r[3]) for r in rows):.4f} deg")
