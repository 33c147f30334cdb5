// The names of the features ris measures, as code refers to them: one spelling each, checked by the compiler.
// The image features are vision::image_feature_schema()'s (thesis 4.1.3), metric_area the object schema's
// (vision::object_feature_schema()).
#pragma once

namespace ris::features::name {

inline constexpr const char* centroid_x = "centroid_x";          ///< [px] (u right); [m] in a cloud
inline constexpr const char* centroid_y = "centroid_y";          ///< [px] (v down); [m] in a cloud
inline constexpr const char* area = "area";                      ///< [px²]
inline constexpr const char* rotation = "rotation";              ///< [deg], periodic over 180
inline constexpr const char* max_axis = "max_axis";              ///< [px]
inline constexpr const char* min_axis = "min_axis";              ///< [px]
inline constexpr const char* aspect_ratio = "aspect_ratio";      ///< min / max axis
inline constexpr const char* rectangularity = "rectangularity";  ///< area / box
inline constexpr const char* solidity = "solidity";              ///< contour / convex hull
inline constexpr const char* arc = "arc";                        ///< perimeter [px]
inline constexpr const char* radius = "radius";                  ///< minimum enclosing circle [px]
inline constexpr const char* circularity = "circularity";        ///< 4π area / perimeter², 1 for a disc (ris)
inline constexpr const char* r_mean = "r_mean";
inline constexpr const char* r_std = "r_std";
inline constexpr const char* g_mean = "g_mean";
inline constexpr const char* g_std = "g_std";
inline constexpr const char* b_mean = "b_mean";
inline constexpr const char* b_std = "b_std";
inline constexpr const char* h_mean = "h_mean";  ///< [deg], periodic over 360
inline constexpr const char* h_std = "h_std";
inline constexpr const char* s_mean = "s_mean";
inline constexpr const char* s_std = "s_std";
inline constexpr const char* v_mean = "v_mean";
inline constexpr const char* v_std = "v_std";
inline constexpr const char* metric_area = "metric_area";  ///< [m²]: pixel area × depth² / (fx fy)

}  // namespace ris::features::name
