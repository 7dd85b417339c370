// GET /api/scenes/{id}/geometry: the true scene as the page draws it (world frame, metres).
export type Xy = [number, number];
export type Xyz = [number, number, number];
export interface Pose3 { position_m: Xyz; orientation_wxyz: [number, number, number, number] }
export interface Mesh { vertices_m: number[]; triangles: number[] }
export interface SceneObject {
  index: number; id: string; is_target: boolean; footprint_m: Xy[];
  z_min_m: number; z_max_m: number; center_m: Xyz; mesh: Mesh;
}
export interface SceneGeometry {
  table: { footprint_m: Xy[]; top_z_m: number };
  objects: SceneObject[];
  obstacles: { footprint_m: Xy[]; height_m: number }[];
  robot_start: { x_m: number; y_m: number; yaw_rad: number };
  target_rough_box: { min_m: Xyz; max_m: Xyz };
  camera: {
    T_W_C: Pose3;
    intrinsics: { fx_px: number; fy_px: number; cx_px: number; cy_px: number; width_px: number; height_px: number };
  };
}
