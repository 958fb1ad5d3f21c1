//! The course's labs as the manual states them: what each asks, its extra tasks with the manual's
//! points, and the crate that holds it. The student starter's README is written from this table.

/// One program of the course.
pub struct Lab {
    /// The crate (and binary, and `shaders/` folder) name.
    pub name: &'static str,
    /// The manual's chapter, in Croatian as the manual has it.
    pub chapter: &'static str,
    /// What the program must do, in a sentence or two.
    pub asks: &'static str,
    /// The required tasks, then the optional extra tasks ("Dodatni napredniji zadaci za vježbu").
    pub tasks: &'static [Task],
    /// The most the extras of this lab count for, in tenths of a point, where the manual caps them.
    pub extras_max_tenths: Option<u32>,
    /// Headless runs that show the lab's main picture and, where it shows, each extra task: the
    /// grader compares a student's pictures with the reference's, the gallery commits them.
    pub scenarios: &'static [Scenario],
}

/// One headless run of a lab's program and the picture it ends with.
pub struct Scenario {
    /// The picture's file stem, unique within the lab (`main`, `integer`, ...).
    pub name: &'static str,
    /// What the picture shows, in a sentence.
    pub shows: &'static str,
    /// The program's arguments besides `--headless` and `--screenshot PATH` (a model path,
    /// `--size`, `--input SCRIPT`), as a shell would pass them.
    pub args: &'static [&'static str],
}

/// One task of a lab.
pub struct Task {
    pub what: &'static str,
    /// An extra task's points in tenths ("0.3 boda" is 3); `None` for a required task.
    pub tenths: Option<u32>,
    /// The acceptance tests that check it, as libtest names them (`module::test` inside their
    /// test binary).
    pub tests: &'static [&'static str],
    /// The manual's section of the task, where it is not the lab's (`Lab::section`).
    pub section: Option<&'static str>,
    /// Where the student writes it: words of the `// task:` lines of its solution regions (the
    /// starter's `// TODO(student):` lines), each naming one or more regions.
    pub todos: &'static [&'static str],
}

const fn required(what: &'static str, tests: &'static [&'static str]) -> Task {
    Task {
        what,
        tenths: None,
        tests,
        section: None,
        todos: &[],
    }
}

const fn extra(tenths: u32, what: &'static str, tests: &'static [&'static str]) -> Task {
    Task {
        what,
        tenths: Some(tenths),
        tests,
        section: None,
        todos: &[],
    }
}

impl Task {
    /// The task written where `todos` says (words of its regions' `// task:` lines).
    const fn at(self, todos: &'static [&'static str]) -> Task {
        Task { todos, ..self }
    }

    /// The task in section `section` of the manual, not the lab's.
    const fn section(self, section: &'static str) -> Task {
        Task {
            section: Some(section),
            ..self
        }
    }
}

impl Scenario {
    /// The shell command, run from the workspace root, that renders this scenario of `lab` into
    /// `png`.
    pub fn command_line(&self, lab: &Lab, png: &str) -> String {
        let mut line = format!("cargo run -p {} -- --headless", lab.name);
        for arg in self.args {
            line.push(' ');
            line.push_str(&shell_quote(arg));
        }
        line.push_str(" --screenshot ");
        line.push_str(&shell_quote(png));
        line
    }
}

/// `arg` as a POSIX shell reads it back: bare when it has nothing the shell would interpret.
fn shell_quote(arg: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c);
    if !arg.is_empty() && arg.chars().all(plain) {
        arg.to_string()
    } else {
        format!("'{}'", arg.replace('\'', r"'\''"))
    }
}

impl Lab {
    /// The manual's section of the lab's task: the last parenthesis of its chapter
    /// ("... (5.2.1, 5.2.3)" gives "5.2.1, 5.2.3").
    pub fn section(&self) -> &'static str {
        let chapter = self.chapter;
        match (chapter.rfind('('), chapter.rfind(')')) {
            (Some(open), Some(close)) if open < close => &chapter[open + 1..close],
            _ => chapter,
        }
    }

    /// The manual's section of `task` (the lab's unless the task names its own).
    pub fn section_of(&self, task: &Task) -> &'static str {
        task.section.unwrap_or_else(|| self.section())
    }
}

/// Four vertices of a convex quadrilateral on lab 2's 48 x 48 raster (480 x 480), clockwise on the
/// screen, for the scenarios of vjezba2.
macro_rules! v2_polygon {
    () => {
        "click 105 385; click 405 405; click 425 125; click 185 65"
    };
}

/// Lab 3's five clicks at 640 x 480: three red, a green and a blue.
macro_rules! v3_clicks {
    () => {
        "key 1; click 80 400; click 200 120; click 320 400; key 2; click 440 120; key 3; \
         click 560 400"
    };
}

/// Lab 7's four control points from four camera positions (the path of its tests).
macro_rules! v7_four_points {
    () => {
        "key p; down w; frames 45; up w; down a; frames 45; up a; key tab; mouse 60 0; key p; \
         down w; frames 45; up w; down d; frames 90; up d; mouse -40 30; key p; down q; frames 45; \
         up q; down s; frames 60; up s; down d; frames 30; up d; mouse 0 -30; key p"
    };
}

/// From the fourth point, the camera backs off and turns to see the points and curves whole.
macro_rules! v7_overview {
    () => {
        "mouse -150 -50; down s; frames 150; up s; down e; frames 30; up e; down a; frames 30; up a"
    };
}

/// The four points, seen whole.
macro_rules! v7_points {
    () => {
        concat!(v7_four_points!(), "; ", v7_overview!())
    };
}

/// Lab 1's scenarios draw these segments (clicks at fragment centres of a 40 x 40 raster): a
/// shallow and a steep one, a horizontal one and a diagonal, in both click orders.
macro_rules! vjezba1_segments {
    () => {
        "click 25 375; click 375 215; click 205 45; click 125 375; click 385 205; \
         click 35 205; click 65 65; click 345 335"
    };
}
const VJEZBA1_SEGMENTS: &str = vjezba1_segments!();

/// The sixteen programs, in the order of the manual.
pub const LABS: &[Lab] = &[
    Lab {
        name: "primjer-glm",
        chapter: "Osnovne matematičke operacije u računalnoj grafici (Zadatak)",
        asks: "Solve the system x + y + z = 6, -x - 2y + z = -2, 2x + y + 3z = 13 and compute the \
               barycentric coordinates of T(6, -6, 13) in the triangle A(1, -1, 2), B(1, -2, 1), \
               C(1, 1, 3).",
        tasks: &[
            required(
                "system (14) solved by the inverse matrix",
                &[
                    "solve::tests::manual_linear_system_by_inverse",
                    "tests::the_manual_system_has_solution_1_2_3",
                ],
            )
            .at(&["solve system 14", "when is the 3x3 matrix singular"]),
            required(
                "barycentric coordinates of T",
                &[
                    "solve::tests::manual_barycentric_task",
                    "tests::the_manual_point_has_coordinates_9_minus2_minus1",
                ],
            )
            .at(&["barycentric coordinates of T by system 8"]),
        ],
        extras_max_tenths: None,
        scenarios: &[],
    },
    Lab {
        name: "primjer-opengl",
        chapter: "Laboratorijska vježba 5, 5.2 Priprema",
        asks: "Tile the window with the examples' viewports as figure 5.1 shows, every viewport \
               with the same aspect ratio.",
        tasks: &[
            required(
                "viewports of one aspect ratio tiling the window, no empty place (figure 5.1)",
                &[
                    "tests::tiling_of_known_windows",
                    "tests::tiling_fills_any_window_with_one_aspect_ratio",
                    "key_t_tiles_the_default_window_with_no_empty_place",
                    "key_t_tiles_show_the_panels",
                ],
            )
            .at(&["tile the window"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Key T at 640x240: the five panels tile the window, every viewport of one \
                        aspect ratio, here in one row of five (figure 5.1).",
                args: &["--size", "640x240", "--input", "key t"],
            },
            Scenario {
                name: "grid",
                shows: "The template's five ways of drawing triangles, each in its viewport of the \
                        2 x 3 grid.",
                args: &["--size", "600x400"],
            },
        ],
    },
    Lab {
        name: "primjer-assimp",
        chapter: "Laboratorijska vježba 4 (primjerASSIMP)",
        asks: "Nothing to write: read how assimp's import is printed; labs 4, 8 and 9 load models \
               the same way.",
        tasks: &[],
        extras_max_tenths: None,
        scenarios: &[],
    },
    Lab {
        name: "vjezba1",
        chapter: "Laboratorijska vježba 1: Crtanje linija na rasterskim prikaznim jedinicama (1.2)",
        asks: "Lines entered with the mouse (two clicks each) drawn in blue with Bresenham's \
               algorithm; the right button toggles clipping to the centred half-size window, \
               whose border is drawn in green.",
        tasks: &[
            required(
                "segments from two clicks, drawn in blue with Bresenham's algorithm",
                &[
                    "clicks_light_exactly_the_bresenham_fragments_in_blue",
                    "line::tests::float_line_in_all_eight_octants_and_axes",
                ],
            )
            .at(&["the first click starts a segment", "Bresenham's line with the float decision", "the helpers your Bresenham lines share"]),
            required(
                "clipping to the centred half window with its green border, toggled by the right button",
                &[
                    "clipping_draws_the_green_border_and_nothing_blue_outside",
                    "clip::tests::sizes_and_centred_half",
                ],
            )
            .at(&["first draw the border of the sub-region", "a right click inverts", "the sub-region of half the window"]),
            extra(
                2,
                "line colour by the distance between its end points",
                &[
                    "line::tests::length_colours",
                ],
            )
            .at(&["the colour of a line by the distance"]),
            extra(
                3,
                "Bresenham with integer variables only",
                &[
                    "line::tests::integer_line_in_all_eight_octants_and_axes",
                    "integer_bresenham_lights_the_same_fragments",
                    "key_i_switches_to_the_integer_bresenham",
                ],
            )
            .at(&["Bresenham's line with integer variables only"]),
            extra(
                5,
                "antialiased lines",
                &[
                    "line::tests::wu_splits_coverage_between_two_fragments",
                    "antialiasing_blends_each_column_by_the_distance_to_the_ideal_line",
                ],
            )
            .at(&["Xiaolin Wu's"]),
            extra(
                10,
                "Cohen-Sutherland clipping (book, 8.8)",
                &[
                    "clip::tests::cohen_sutherland_known_cases",
                    "key_c_clips_the_endpoints_with_cohen_sutherland",
                ],
            )
            .at(&["Cohen-Sutherland clipping of a segment"]),
        ],
        extras_max_tenths: Some(10),
        scenarios: &[
            Scenario {
                name: "main",
                shows: "four segments in every direction, drawn in blue with Bresenham",
                args: &["--size", "400x400", "--input", VJEZBA1_SEGMENTS],
            },
            Scenario {
                name: "clipping",
                shows: "the same segments clipped to the centred half window, its border green",
                args: &["--size", "400x400", "--input", concat!("rclick 200 200; ", vjezba1_segments!())],
            },
            Scenario {
                name: "length",
                shows: "extra: each segment coloured by its length",
                args: &["--size", "400x400", "--input", concat!("key L; ", vjezba1_segments!())],
            },
            Scenario {
                name: "antialiased",
                shows: "extra: the segments antialiased (Xiaolin Wu)",
                args: &["--size", "400x400", "--input", concat!("key A; ", vjezba1_segments!())],
            },
        ],
    },
    Lab {
        name: "vjezba2",
        chapter: "Laboratorijska vježba 2: Crtanje i popunjavanje poligona (2.2)",
        asks:
            "A polygon entered with the mouse, edges drawn with lab 1's Bresenham, a warning when \
               a new vertex would make it concave; the right button fills it (the convex fill), \
               then classifies clicked points: red outside, green inside or on the edge (book, \
               4.2.3).",
        tasks: &[
            required(
                "vertices from clicks, edges with lab 1's Bresenham, a warning for a concave vertex",
                &[
                    "edges_are_drawn_with_bresenham_while_defining",
                    "a_concave_vertex_gets_a_warning_and_is_refused_unless_allowed",
                    "polygon::tests::adding_vertices_one_by_one",
                ],
            )
            .at(&["add the clicked vertex", "while defining, draw every edge", "whether a polygon is convex", "whether adding a vertex keeps the polygon convex", "the vertex order from the sign"]),
            required(
                "the convex fill after the right button",
                &[
                    "polygon::tests::fill_of_a_triangle_both_orders",
                    "polygon::tests::fill_rows_of_the_worked_case",
                    "right_click_fills_then_tests_points_red_and_green",
                ],
            )
            .at(&["the convex scanline fill", "the first right click fills"]),
            required(
                "points classified red outside, green inside or on the edge (book, 4.2.3)",
                &[
                    "polygon::tests::point_classification_for_both_orders",
                    "right_click_fills_then_tests_points_red_and_green",
                ],
            )
            .at(&["the equation a x + b y + c = 0", "the point-polygon test", "the first right click fills"]),
            extra(
                2,
                "print the interior angle of the last three vertices",
                &[
                    "polygon::tests::interior_angles",
                    "key_u_prints_the_interior_angle_of_the_last_three_vertices",
                ],
            )
            .at(&["the interior angle"]),
            extra(
                3,
                "colour the interior by the distance to the nearest vertex",
                &[
                    "polygon::tests::distances_to_the_nearest_vertex",
                    "key_v_colours_the_interior_by_the_distance_to_the_nearest_vertex",
                ],
            )
            .at(&["nearest vertex"]),
            extra(
                5,
                "colour the whole raster by the distance to the nearest edge",
                &[
                    "polygon::tests::distances_to_the_nearest_edge",
                    "key_e_colours_every_fragment_by_the_distance_to_the_nearest_edge",
                ],
            )
            .at(&["nearest edge"]),
        ],
        extras_max_tenths: Some(5),
        scenarios: &[
            Scenario {
                name: "main",
                shows: "A convex quadrilateral from four clicks, filled by the first right click; \
                        four tested points, green inside, red outside.",
                args: &[
                    "--size",
                    "480x480",
                    "--input",
                    concat!(
                        v2_polygon!(),
                        "; rclick 1 1; rclick 255 255; rclick 445 445; rclick 95 145; \
                         rclick 305 105"
                    ),
                ],
            },
            Scenario {
                name: "edges",
                shows: "The same four vertices before the fill: the edges drawn with lab 1's \
                        Bresenham.",
                args: &["--size", "480x480", "--input", v2_polygon!()],
            },
            Scenario {
                name: "vertex-distance",
                shows: "Extra (V): the filled interior coloured by the distance to the nearest \
                        vertex.",
                args: &[
                    "--size",
                    "480x480",
                    "--input",
                    concat!("key v; ", v2_polygon!(), "; rclick 1 1"),
                ],
            },
            Scenario {
                name: "edge-distance",
                shows: "Extra (E): every fragment of the raster coloured by its distance to the \
                        nearest edge.",
                args: &[
                    "--size",
                    "480x480",
                    "--input",
                    concat!("key e; ", v2_polygon!(), "; rclick 1 1"),
                ],
            },
        ],
    },
    Lab {
        name: "vjezba3",
        chapter: "Laboratorijska vježba 3: Prvi program u OpenGL-u (3.2)",
        asks: "Filled triangles entered with the mouse (each click after the third adds one), in \
               the current colour shown in a corner square (r/g/b and +/-), drawn indexed with \
               glDrawElements and no duplicated vertex data.",
        tasks: &[
            required(
                "triangles from clicks (each click after the third adds one), drawn indexed with glDrawElements",
                &[
                    "five_clicks_give_three_triangles_in_the_chosen_colours",
                    "buffers_hold_one_vertex_per_click_and_exactly_the_expected_indices",
                    "drawing::tests::every_click_after_the_second_closes_a_triangle",
                ],
            )
            .at(&["the index list: from the third click", "the VAO of the clicked triangles", "send the drawing to the GPU", "the draw call of the triangles"]),
            required(
                "the current colour in a corner square, changed with r/g/b and +/-",
                &[
                    "corner_square_shows_the_current_colour_at_once",
                    "the_square_is_drawn_with_draw_arrays_triangles_and_a_uniform_colour",
                    "picker::tests::plus_and_minus_change_the_selected_component_within_0_1",
                ],
            )
            .at(&["the colour square's vertices", "the draw call of the colour square", "change the current colour", "colour the fragment with the current colour"]),
            extra(
                3,
                "thick black lines through the points with GL_LINE_STRIP",
                &[
                    "thick_black_lines_join_the_points_in_order",
                    "thick_lines_are_line_width_pixels_wide",
                ],
            )
            .at(&["the lines through the clicks in order", "thick lines"]),
            extra(
                5,
                "a rubber-band triangle to the cursor, updated with glBufferSubData",
                &[
                    "rubber_band_follows_the_pointer_with_buffer_sub_data",
                ],
            )
            .at(&["rubber-band", "rewrite only the pointer's vertex"]),
            extra(
                3,
                "GL_TRIANGLE_STRIP with glDrawElements and with glDrawArrays",
                &[
                    "strip_modes_draw_the_same_triangles",
                ],
            )
            .at(&["GL_TRIANGLE_STRIP"]),
            extra(
                5,
                "colours animated by time in the vertex shader and by gl_FragCoord",
                &[
                    "key_t_cycles_vertex_colours_by_the_time",
                    "key_f_colours_by_the_window_position",
                ],
            )
            .at(&["u_time", "gl_FragCoord"]),
        ],
        extras_max_tenths: Some(10),
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Five clicks (three red, a green, a blue): three indexed triangles with \
                        interpolated colours; the square shows the colour after R +++++ and G +++.",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    concat!(
                        v3_clicks!(),
                        "; key r; key plus; key plus; key plus; key plus; key plus; \
                         key g; key plus; key plus; key plus"
                    ),
                ],
            },
            Scenario {
                name: "thick-lines",
                shows: "Extra (L): thick black lines through the points in click order.",
                args: &["--size", "640x480", "--input", concat!(v3_clicks!(), "; key l")],
            },
            Scenario {
                name: "rubber-band",
                shows: "Extra (E): the rubber-band triangle from the last two clicks to the \
                        pointer, in yellow.",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    concat!(v3_clicks!(), "; key 4; move 600 160; key e"),
                ],
            },
            Scenario {
                name: "time",
                shows: "Extra (T): the main picture's red, green and blue clicks with the \
                        colours changed by the time, after 1.5 s (each channel swings between 0 \
                        and 1 from its own value, so the vertices stay different).",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    concat!("key t; ", v3_clicks!(), "; frames 90"),
                ],
            },
            Scenario {
                name: "fragcoord",
                shows: "Extra (F): fragment colours mixed with a colour from gl_FragCoord.",
                args: &["--size", "640x480", "--input", concat!("key f; ", v3_clicks!())],
            },
        ],
    },
    Lab {
        name: "vjezba4",
        chapter: "Laboratorijska vježba 4: 3D tijela (4.3)",
        asks: "Load a model with assimp, normalise it into the 2x2x2 cube at the origin with \
               translation and scaling matrices, draw it as a wireframe; classify points against \
               the body with the planes of its faces.",
        tasks: &[
            required(
                "the normalised model as a wireframe",
                &[
                    "normalize::tests::a_known_box_gets_the_manuals_matrix",
                    "normalize::tests::a_flat_model_normalises_and_a_point_does_not",
                    "normalising_a_known_box_gives_the_manuals_matrix_and_bounds",
                    "wireframe_lies_in_the_projected_square_and_spans_it",
                    "keys_m_and_shift_m_show_each_model_normalised",
                ],
            )
            .at(&["normalisation:", "draw the body as a wireframe"]),
            required(
                "points classified against the body with the planes of its faces",
                &[
                    "plane_test_verdicts_for_the_cube",
                    "body::tests::cube_points_inside_surface_outside",
                    "plane::tests::all_three_points_satisfy_the_equation",
                ],
            )
            .at(&["the point and the convex body", "the plane of a triangle", "the test value ax + by + cz + d", "ray casting: count the crossings", "one ray against one triangle"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "The robot head normalised into [-1, 1]^3 as a wireframe, the cube's \
                        outline in blue, seen from the front.",
                args: &["--size", "640x480"],
            },
            Scenario {
                name: "three-quarter",
                shows: "Key V: the same turned to a three-quarter view, the whole cube [-1, 1]^3 \
                        around the head.",
                args: &["--size", "640x480", "--input", "key v"],
            },
        ],
    },
    Lab {
        name: "vjezba5a",
        chapter: "Laboratorijska vježba 5: Matrice modela, pogleda i projekcije (5.2.1, 5.2.3)",
        asks: "Two instances of a normalised model with model, view and projection matrices made \
               by glam, each sent to the shaders as a uniform; mouse and w/s/a/d/e/q move the \
               camera.",
        tasks: &[
            required(
                "two instances with their model matrices, the view by lookAt and the projection by frustum (5.2.1)",
                &[
                    "default_view_is_figure_5_2c",
                    "key_r_draws_the_manuals_figure_5_2c_in_a_square",
                    "the_projection_is_glams_frustum_of_the_view_volume",
                    "each_matrix_is_its_own_uniform",
                    "objects_of_one_mesh_and_shader_bind_the_vao_once_per_frame",
                ],
            )
            .at(&["bring in the model, view and projection", "move, turn and scale the second instance", "the view matrix of the camera with glam's lookAt", "the perspective projection with glam"])
            .section("5.2.1"),
            required(
                "the mouse and w/s/a/d/e/q move the camera (5.2.3)",
                &[
                    "each_key_moves_along_the_manuals_local_axis",
                    "keys_move_and_the_mouse_turns_frame_rate_independently",
                ],
            )
            .at(&["the mouse turns the steered transform", "the held keys w/s/a/d/e/q"])
            .section("5.2.3"),
            extra(
                3,
                "the axes of the global coordinate system",
                &[
                    "key_x_draws_the_global_axes_in_their_colours",
                ],
            )
            .at(&["the axes of the global coordinate system"]),
            extra(
                5,
                "the local axes of every object",
                &[
                    "key_l_draws_each_objects_local_axes",
                ],
            )
            .at(&["the local axes of every object"]),
            extra(
                5,
                "steer any object instead of the camera",
                &[
                    "key_1_steers_object_1_and_key_0_the_camera",
                    "objects_can_be_steered_and_the_camera_reset",
                ],
            )
            .at(&["steer the selected object"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Two instances of the normalised cube with their model matrices, seen by \
                        lookAt and a perspective projection (figure 5.2c).",
                args: &["--size", "640x480"],
            },
            Scenario {
                name: "camera",
                shows: "The camera steered: the mouse turned it, S moved it back and Q up (5.2.3).",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    "key tab; mouse 80 40; down s; frames 40; up s; down q; frames 20; up q",
                ],
            },
            Scenario {
                name: "figure-5.2c",
                shows: "Key R: the manual's check, lookAt((3,4,1), 0, y) and frustum(-0.5, 0.5, \
                        -0.5, 0.5, 1, 100) in the centred square.",
                args: &["--size", "640x480", "--input", "key r"],
            },
            Scenario {
                name: "global-axes",
                shows: "Extra (X): the global axes, x red, y green, z blue.",
                args: &["--size", "640x480", "--input", "key x"],
            },
            Scenario {
                name: "local-axes",
                shows: "Extra (L): every object's local axes.",
                args: &["--size", "640x480", "--input", "key l"],
            },
            Scenario {
                name: "steer-object",
                shows: "Extra (2): object 2 steered instead of the camera, moved right and forward \
                        along its own axes.",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    "key 2; down d; frames 30; up d; down w; frames 20; up w",
                ],
            },
        ],
    },
    Lab {
        name: "vjezba5b",
        chapter: "Laboratorijska vježba 5: Matrice modela, pogleda i projekcije (5.2.2)",
        asks: "Lab 5a's program with every model, view and projection matrix built by your own \
               functions (translate3d, rotate3d, scale3d, look_at, frustum).",
        tasks: &[
            required(
                "the model matrices by your own translate3d, scale3d and rotate3d (5.2.2, first step)",
                &[
                    "translate_equals_glam",
                    "scale_equals_glam",
                    "rotate_equals_glam",
                    "own_matrices_equal_glams",
                    "each_own_matrix_is_its_own_uniform",
                ],
            )
            .at(&["translate3D", "scale3D", "rotate3D", "u_drop_z"]),
            required(
                "the view matrix by your own look_at (5.2.2)",
                &[
                    "view_matrix_matches_the_lab5_table",
                    "look_at_equals_glam",
                ],
            )
            .at(&["lookAtMatrix"]),
            required(
                "the projection by your own frustum (5.2.2, second step)",
                &[
                    "projection_matches_the_lab5_table",
                    "symmetric_frustum_equals_glam_perspective",
                ],
            )
            .at(&["frustum, the perspective projection"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Lab 5a's picture with the own translate3d, rotate3d, scale3d, look_at and \
                        frustum.",
                args: &["--size", "640x480"],
            },
            Scenario {
                name: "figure-5.2b",
                shows: "Key Z: the view matrix only, z dropped (figure 5.2b); parts of the cube \
                        fall outside the window.",
                args: &["--size", "640x480", "--input", "key z"],
            },
        ],
    },
    Lab {
        name: "vjezba6",
        chapter: "Laboratorijska vježba 6: Uklanjanje skrivenih poligona (6.3)",
        asks: "Two wireframe bodies without their back faces, removed in geometry shaders: one in \
               scene space, the other in projection space.",
        tasks: &[
            required(
                "back faces removed in scene space in a geometry shader (6.3)",
                &[
                    "gpu_front_faces_equal_the_cpus_for_both_algorithms",
                    "culling::tests::cube_seen_from_a_corner",
                    "golden_images",
                ],
            )
            .at(&["give the scene-space geometry shader the eye", "algorithm 1 or 2"]),
            required(
                "back faces removed in projection space in a geometry shader (6.3)",
                &[
                    "gpu_front_faces_equal_the_cpus_for_both_algorithms",
                    "culling_is_right_for_faces_crossing_the_eye_plane_or_behind_the_eye",
                ],
            )
            .at(&["algorithm 3"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Two cubes without their back faces: the left culled in scene space, the \
                        right in projection space (geometry shaders).",
                args: &["--size", "640x480"],
            },
            Scenario {
                name: "head",
                shows: "Key H, closer: both bodies are the robot head, back faces removed (figure \
                        6.1).",
                args: &["--size", "640x480", "--input", "key h; down w; frames 50; up w"],
            },
        ],
    },
    Lab {
        name: "vjezba7",
        chapter: "Laboratorijska vježba 7: Bezierova krivulja (7.2)",
        asks: "Control points added at the camera's position; draw the control polygon, the \
               approximating Bezier curve (Bernstein polynomials) and the interpolating curve \
               through the last four points; space animates the camera along the latter.",
        tasks: &[
            required(
                "the control polygon and the approximating Bezier curve by Bernstein polynomials (7.7, 7.8)",
                &[
                    "bezier::tests::bernstein_equals_de_casteljau",
                    "scripted_points_draw_polygon_and_both_curves",
                    "curves_are_drawn_where_the_cpu_projects_them",
                ],
            )
            .at(&["Curve, like Mesh", "the Bernstein polynomials", "the point p(t)", "n points of the curve at uniform t"]),
            required(
                "the interpolating curve through the last four points (7.17)",
                &[
                    "bezier::tests::interpolating_cubic_passes_through_its_points",
                    "scripted_points_draw_polygon_and_both_curves",
                ],
            )
            .at(&["the control polygon R = B^-1 P of the cubic"]),
            required(
                "the camera flies along the interpolating curve (space)",
                &[
                    "flight_follows_the_curve_at_constant_speed",
                ],
            )
            .at(&["Space: the eye moves in time"]),
            extra(
                5,
                "the camera looks along the curve's tangent",
                &[
                    "bezier::tests::tangent_matches_finite_differences_and_end_edges",
                    "flight_looks_along_the_tangent_or_slerps_the_stored_orientations",
                ],
            )
            .at(&["the tangent p'(t)", "the eye looks along the curve's tangent"]),
            extra(
                5,
                "the camera's orientation interpolated with SLERP",
                &[
                    "slerp_interpolates_the_stored_orientations_piece_by_piece",
                ],
            )
            .at(&["SLERP"]),
            extra(
                10,
                "the Bezier curve made in a geometry shader",
                &[
                    "geometry_shader_draws_the_same_cubics",
                    "geometry_shader_draws_as_many_points_as_its_primitive_holds",
                ],
            )
            .at(&["the geometry shader builds the curves", "u_samples points at uniform t"]),
            extra(
                10,
                "an interpolating curve through any number of points",
                &[
                    "bezier::tests::n_point_curve_passes_through_every_point",
                    "n_point_curve_passes_through_every_point",
                ],
            )
            .at(&["the control polygon of the curve through all n points"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Four control points from camera positions: the control polygon (black), \
                        the Bezier curve (purple) and the interpolating cubic (blue).",
                args: &["--size", "640x480", "--input", v7_points!()],
            },
            Scenario {
                name: "flight",
                shows: "Space: the camera 2.5 s along the interpolating cubic, looking at the \
                        origin.",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    concat!(v7_points!(), "; key space; frames 150"),
                ],
            },
            Scenario {
                name: "tangent",
                shows: "Extra (L): the same flight looking along the curve's tangent.",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    concat!(v7_points!(), "; key l; key space; frames 150"),
                ],
            },
            Scenario {
                name: "slerp",
                shows: "Extra (L twice): the same flight with the stored orientations interpolated \
                        by SLERP.",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    concat!(v7_points!(), "; key l; key l; key space; frames 150"),
                ],
            },
            Scenario {
                name: "geometry-shader",
                shows: "Extra (G): the curves of the four points built in the geometry shader.",
                args: &["--size", "640x480", "--input", concat!(v7_points!(), "; key g")],
            },
            Scenario {
                name: "n-points",
                shows: "Extra (N): a fifth point, and the interpolating curve through all five.",
                args: &[
                    "--size",
                    "640x480",
                    "--input",
                    concat!(
                        v7_four_points!(),
                        // The fifth point, and back to where the fourth was taken.
                        "; down e; frames 60; up e; down a; frames 30; up a; key p; ",
                        "down q; frames 60; up q; down d; frames 30; up d; ",
                        v7_overview!(),
                        "; key n"
                    ),
                ],
            },
        ],
    },
    Lab {
        name: "vjezba8a",
        chapter: "Laboratorijska vježba 8: Sjenčanje (8.2.1, konstantno)",
        asks: "Flat shading: the geometry shader computes the Phong intensity at each triangle's \
               centre from its normal.",
        tasks: &[
            required(
                "constant shading: Phong's model at each triangle's centre in the geometry shader (8.2.1)",
                &[
                    "geometry_shader_equals_the_cpu_model_at_each_triangles_centre",
                    "one_colour_per_triangle",
                ],
            )
            .at(&["constant shading: the normal of the triangle's plane"]),
            required(
                "the z-buffer",
                &[
                    "key_z_nearest_quad_with_the_z_buffer_last_drawn_without",
                ],
            )
            .at(&["the z-buffer: the depth test"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Constant shading: one Phong colour per triangle, computed at its centre in \
                        the geometry shader (figure 8.6a).",
                args: &["--size", "600x400"],
            },
        ],
    },
    Lab {
        name: "vjezba8b",
        chapter: "Laboratorijska vježba 8: Sjenčanje (8.2.2, Gouraudovo)",
        asks: "Gouraud shading: the vertex shader computes Phong's model with vertex normals, the \
               fragment shader passes the interpolated intensity on.",
        tasks: &[
            required(
                "Gouraud shading: Phong's model per vertex in the vertex shader (8.2.2)",
                &[
                    "vertex_shader_equals_the_cpu_model_interpolated",
                    "gouraud_colours_vary_inside_triangles",
                ],
            )
            .at(&["Gouraud shading"]),
            required(
                "the z-buffer",
                &[
                    "key_z_nearest_quad_with_the_z_buffer_last_drawn_without",
                ],
            )
            .at(&["the z-buffer: the depth test"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Gouraud shading: the Phong model per vertex, the colour interpolated \
                        (figure 8.6b).",
                args: &["--size", "600x400"],
            },
        ],
    },
    Lab {
        name: "vjezba8c",
        chapter: "Laboratorijska vježba 8: Sjenčanje (8.2.3, Phongovo)",
        asks: "Phong shading: interpolated normals and the lighting model per fragment, with the \
               material and light read through assimp.",
        tasks: &[
            required(
                "Phong shading: Phong's model per fragment with interpolated normals (8.2.3)",
                &[
                    "glsl_equals_the_cpu_model_for_every_option",
                    "back_lit_surface_gets_only_ambient_light",
                    "phong_shading_varies_inside_triangles",
                ],
            )
            .at(&["Phong shading: the vertex normal", "the Phong model per light and colour channel"]),
            required(
                "the z-buffer",
                &[
                    "key_z_nearest_quad_with_the_z_buffer_last_drawn_without",
                    "z_buffer_off_shows_the_chapters_errors",
                ],
            )
            .at(&["the z-buffer: the depth test"]),
            required(
                "vertex normals by formula 8.1 for a model without them (8.2)",
                &[
                    "normals::tests::a_large_and_a_small_triangle_count_the_same",
                    "normals::tests::cube_vertex_normals_are_the_mean_of_three_faces",
                    "key_n_replaces_a_wrong_file_normal_by_formula_8_1",
                    "key_m_shows_the_cube_as_the_cpu_model_says",
                ],
            )
            .at(&["vertex normals by formula 8.1"]),
            extra(
                5,
                "another shading method, e.g. the cartoon shading of figure 8.7",
                &[
                    "glsl_equals_the_cpu_model_for_every_option",
                    "golden_extras_three_lights_toon_and_rough",
                ],
            )
            .at(&["toon shading"]),
            extra(
                5,
                "more material parameters, e.g. roughness",
                &[
                    "glsl_equals_the_cpu_model_for_every_option",
                    "golden_extras_three_lights_toon_and_rough",
                ],
            )
            .at(&["roughness"]),
            extra(
                10,
                "several light sources and how their intensities add up",
                &[
                    "key_x_maps_sums_above_one_by_clamp_scale_and_reinhard",
                    "golden_extras_three_lights_toon_and_rough",
                ],
            )
            .at(&["sums of several lights"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Phong shading: the Phong model per fragment with interpolated normals \
                        (figure 8.6c).",
                args: &["--size", "600x400"],
            },
            Scenario {
                name: "toon",
                shows: "Extra (T): toon shading, the diffuse factor in four steps (figure 8.7).",
                args: &["--size", "600x400", "--input", "key t"],
            },
            Scenario {
                name: "roughness",
                shows: "Extra (+ ten times): roughness 1, Oren-Nayar diffuse and a spread \
                        highlight: a flatter look.",
                args: &[
                    "--size",
                    "600x400",
                    "--input",
                    "key plus; key plus; key plus; key plus; key plus; key plus; key plus; \
                     key plus; key plus; key plus",
                ],
            },
            Scenario {
                name: "three-lights",
                shows: "Extra (L): three coloured lights, their intensities added.",
                args: &["--size", "600x400", "--input", "key l"],
            },
        ],
    },
    Lab {
        name: "vjezba9",
        chapter: "Laboratorijska vježba 9: Teksture (9.1)",
        asks: "The diffuse texture of the robot head mapped with its UV coordinates in place of \
               the material's diffuse colour.",
        tasks: &[
            required(
                "the diffuse texture mapped by the UV coordinates in place of Kd (9.1)",
                &[
                    "key_t_takes_kd_from_the_texel_at_uv_and_kd_without_it",
                    "the_texture_adds_detail_that_flat_phong_lacks",
                ],
            )
            .at(&["the diffuse colour from the texture", "the UV coordinates of the vertex", "the Phong model per fragment as in lab 8"]),
            extra(
                3,
                "_Ao.png, the ambient occlusion map",
                &[
                    "ao_darkens_only_the_ambient_term_where_the_map_is_dark",
                ],
            )
            .at(&["ambient occlusion"]),
            extra(
                3,
                "_Glossiness.png, the glossiness map",
                &[
                    "glossiness_sets_the_highlight_where_the_map_says",
                ],
            )
            .at(&["glossiness"]),
            extra(
                5,
                "_Normal.png, the normal map",
                &[
                    "the_normal_map_tilts_the_normal_in_the_tangent_frame_mirrored_uvs_too",
                ],
            )
            .at(&["normal mapping", "the tangent frame"]),
            extra(
                7,
                "_Height.png, the height map",
                &[
                    "parallax_shifts_the_texture_by_the_view_direction",
                ],
            )
            .at(&["parallax mapping", "the tangent frame"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "The robot head, closer, with its diffuse texture in place of Kd.",
                args: &["--size", "600x400", "--input", "down w; frames 30; up w"],
            },
            Scenario {
                name: "ambient-occlusion",
                shows: "Extra (1): the ambient occlusion map darkens the ambient term in the \
                        creases.",
                args: &["--size", "600x400", "--input", "down w; frames 30; up w; key 1"],
            },
            Scenario {
                name: "glossiness",
                shows: "Extra (2): the glossiness map sets the specular exponent per texel.",
                args: &["--size", "600x400", "--input", "down w; frames 30; up w; key 2"],
            },
            Scenario {
                name: "normal-map",
                shows: "Extra (3): the normal map gives the panels and rivets their relief.",
                args: &["--size", "600x400", "--input", "down w; frames 30; up w; key 3"],
            },
            Scenario {
                name: "parallax",
                shows: "Extra (3 and 4): the normal map with parallax mapping from the height map.",
                args: &["--size", "600x400", "--input", "down w; frames 30; up w; key 3; key 4"],
            },
        ],
    },
    Lab {
        name: "vjezba10",
        chapter: "Laboratorijska vježba 10: Mape sjene (10.2)",
        asks: "A scene of more than ten textured objects and one spotlight with shadows: a depth \
               map rendered from the light, then the scene from the camera, lit only by the \
               ambient term in shadow.",
        tasks: &[
            required(
                "the depth map from the light, then the scene from the camera, ambient only in shadow (10.2)",
                &[
                    "the_floor_behind_an_occluder_is_in_shadow_and_open_floor_is_lit",
                ],
            )
            .at(&["pass 1 into the light's map", "pass 1 sees the scene from the light", "pass 2 also", "the shadow test", "V'1 to the depth map"]),
            required(
                "one spotlight",
                &[
                    "outside_the_cone_is_ambient_only",
                    "each_body_shows_its_texel_lit_as_the_phong_model_says",
                ],
            )
            .at(&["spotlight i: nothing outside its cone"]),
            required(
                "more than ten objects, each with its texture (10.2, as lab 9 maps them)",
                &[
                    "more_than_ten_bodies_each_with_the_texture_its_mtl_names",
                    "each_body_shows_its_texel_lit_as_the_phong_model_says",
                ],
            )
            .at(&["the diffuse colour kd from the body's diffuse texture"]),
            extra(
                10,
                "remove the shadow mapping artefacts",
                &[
                    "acne_without_the_bias_none_with_it_and_less_with_slope_bias_or_culling",
                    "pcf_softens_the_edges_of_the_hard_shadows_the_rays_predict",
                ],
            )
            .at(&["against acne", "shadow acne", "percentage-closer filtering"]),
            extra(
                10,
                "three spotlights in the primary colours with overlapping light",
                &[
                    "three_coloured_lights_mix_where_they_overlap",
                    "each_coloured_light_casts_its_own_shadows",
                ],
            )
            .at(&["three spotlights in the primary colours"]),
        ],
        extras_max_tenths: None,
        scenarios: &[
            Scenario {
                name: "main",
                shows: "Twelve textured bodies under one spotlight with shadow mapping: ambient \
                        only in shadow and outside the cone.",
                args: &["--size", "640x360"],
            },
            Scenario {
                name: "shadow-map",
                shows: "Key M: the light's depth map in the corner, linearised, near bright \
                        (figure 10.2b).",
                args: &["--size", "640x360", "--input", "key m"],
            },
            Scenario {
                name: "without-fixes",
                shows: "Extra (B and P off): what the artefact fixes remove: shadow acne without \
                        the bias, hard staircase edges without PCF.",
                args: &["--size", "640x360", "--input", "key b; key p"],
            },
            Scenario {
                name: "three-lights",
                shows: "Extra (L): three spotlights, red, green and blue, each with its own map; \
                        their light adds up where they overlap.",
                args: &["--size", "640x360", "--input", "key l"],
            },
        ],
    },
];

/// The lab of the table named `name`; the error lists the labs (clap's value parser of every
/// command that takes a lab).
pub fn lab(name: &str) -> Result<&'static Lab, String> {
    LABS.iter().find(|lab| lab.name == name).ok_or_else(|| {
        let known: Vec<&str> = LABS.iter().map(|l| l.name).collect();
        format!("`{name}` is not a lab; the labs: {}", known.join(", "))
    })
}

/// `R1`, `R2` for required tasks and `E1`, `E2` for extras, in the table's order (the grader's
/// CSV columns and the Classroom steps use the same).
pub fn tag(lab: &Lab, index: usize) -> String {
    let task = &lab.tasks[index];
    let same_kind = lab.tasks[..index]
        .iter()
        .filter(|t| t.tenths.is_some() == task.tenths.is_some())
        .count();
    format!(
        "{}{}",
        if task.tenths.is_some() { 'E' } else { 'R' },
        same_kind + 1
    )
}

/// "0.3", "1.0": tenths of a point as the manual writes them.
pub fn points(tenths: u32) -> String {
    format!("{}.{}", tenths / 10, tenths % 10)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_lab_crate_is_in_the_table_once() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates");
        let mut crates: Vec<String> = std::fs::read_dir(&root)
            .expect("crates/")
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n != "irg-core")
            .collect();
        crates.sort();
        let mut names: Vec<String> = LABS.iter().map(|l| l.name.to_string()).collect();
        names.sort();
        assert_eq!(names, crates);
    }

    #[test]
    fn extras_fit_the_manual_caps() {
        // Lab 1's extras are 0.2 + 0.3 + 0.5 + 1.0 with a cap of 1.0: the cap is below the sum.
        let lab1 = LABS.iter().find(|l| l.name == "vjezba1").expect("vjezba1");
        let sum: u32 = lab1.tasks.iter().filter_map(|t| t.tenths).sum();
        assert_eq!((sum, lab1.extras_max_tenths), (20, Some(10)));
        assert_eq!(points(3), "0.3");
        assert_eq!(points(10), "1.0");
    }

    #[test]
    fn arguments_are_quoted_only_where_the_shell_needs_it() {
        assert_eq!(shell_quote("480x360"), "480x360");
        assert_eq!(
            shell_quote("resources/glava/glava.obj"),
            "resources/glava/glava.obj"
        );
        assert_eq!(shell_quote("key L; click 10 10"), "'key L; click 10 10'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }
}
