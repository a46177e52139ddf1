// CSV and LAMMPS data files: exact round trips, accepted variants, and every error category
// with a check that the error names the file and the key (column or line).
#include "io/sphere_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace sphlub {
namespace {

namespace fs = std::filesystem;

class SphereFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sphlub_test_sphere_files_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = path(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  fs::path dir_;
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

// Values that a short or locale-dependent format would not give back exactly.
Spheres tricky_spheres() {
  const double vals[] = {0.1,
                         1.0 / 3.0,
                         -0.0,
                         1e-300,
                         4.9406564584124654e-324,
                         1.7976931348623157e308,
                         3.141592653589793,
                         -2.5e-17,
                         123456789.123456789,
                         -7.0};
  Spheres s;
  for (int i = 0; i < 23; ++i) {
    const auto v = [&](int k) { return vals[(i * 7 + k * 3) % 10] * (k % 2 ? -1.0 : 1.0); };
    const double r = std::abs(vals[(i + 3) % 10]) > 0.0 ? std::abs(vals[(i + 3) % 10]) : 0.5;
    s.add(Vec3(v(0), v(1), v(2)), r, 1.0, Vec3(v(3), v(4), v(5)), Vec3(v(6), v(7), v(8)));
  }
  return s;
}

// Runs f, expects an InputError naming `file` and exactly `key`, with `phrase` in the message.
template <class F>
void expect_input_error(F&& f, const std::string& file, const std::string& key,
                        const std::string& phrase) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError with key '" << key << "'";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file) << what;
    EXPECT_EQ(e.key(), key) << what;
    EXPECT_NE(what.find(file), std::string::npos) << what;
    if (!key.empty()) {
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
    EXPECT_NE(what.find(phrase), std::string::npos) << "'" << phrase << "' not in: " << what;
  }
}

// ---- CSV ---------------------------------------------------------------------------------------

TEST_F(SphereFiles, CsvRoundTripIsBitExact) {
  const Spheres s = tricky_spheres();
  const std::string p = path("s.csv");
  write_sphere_csv(p, s);
  const LoadedSpheres l = read_sphere_csv(p);
  ASSERT_EQ(l.size(), s.size());
  EXPECT_TRUE(l.density.empty());
  EXPECT_FALSE(l.has_box);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(same_bits(l.x[i], s.x[i])) << i;
    EXPECT_TRUE(same_bits(l.v[i], s.v[i])) << i;
    EXPECT_TRUE(same_bits(l.omega[i], s.omega[i])) << i;
    EXPECT_TRUE(same_bits(l.radius[i], s.radius[i])) << i;
  }
  // Empty: header only.
  write_sphere_csv(p, Spheres{});
  EXPECT_EQ(read_sphere_csv(p).size(), 0u);
}

TEST_F(SphereFiles, CsvAcceptsCommentsWhitespaceAndCrlf) {
  const std::string p = write("c.csv",
                              "# made by hand\n"
                              "  x , y,z ,radius,vx,vy,vz,wx,wy,wz  \r\n"
                              "\n"
                              "# a comment between rows\n"
                              " 1, 2 ,3,0.5, +4,5,6,7,8,-9e-1\r\n"
                              "   # indented comment\n"
                              "0,0,0,1e0,0,0,0,0,0,0\n");
  const LoadedSpheres l = read_sphere_csv(p);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l.x[0], Vec3(1, 2, 3));
  EXPECT_EQ(l.radius[0], 0.5);
  EXPECT_EQ(l.v[0], Vec3(4, 5, 6));
  EXPECT_EQ(l.omega[0], Vec3(7, 8, -0.9));
  EXPECT_EQ(l.radius[1], 1.0);
}

TEST_F(SphereFiles, CsvErrors) {
  const std::string hdr = "x,y,z,radius,vx,vy,vz,wx,wy,wz\n";
  const std::string row = "1,2,3,0.5,0,0,0,0,0,0\n";
  // Unreadable file.
  const std::string missing = path("does_not_exist.csv");
  expect_input_error([&] { read_sphere_csv(missing); }, missing, "", "cannot open");
  // Empty file / only comments.
  {
    const std::string p = write("empty.csv", "# nothing\n\n");
    expect_input_error([&] { read_sphere_csv(p); }, p, "line 1", "no header");
  }
  // Wrong header: names the expected columns.
  {
    const std::string p = write("h.csv", "# c\nx,y,z,r,vx,vy,vz,wx,wy,wz\n" + row);
    expect_input_error([&] { read_sphere_csv(p); }, p, "line 2", "x,y,z,radius,vx,vy,vz,wx,wy,wz");
    const std::string q = write("h2.csv", "x,y,z,radius,vx,vy,vz\n" + row);
    expect_input_error([&] { read_sphere_csv(q); }, q, "line 1", "must be exactly");
    const std::string r = write("h3.csv", "y,x,z,radius,vx,vy,vz,wx,wy,wz\n" + row);
    expect_input_error([&] { read_sphere_csv(r); }, r, "line 1", "must be exactly");
  }
  // Wrong field count, with the line number.
  {
    const std::string p = write("n.csv", hdr + row + "1,2,3,0.5,0,0,0,0,0\n");
    expect_input_error([&] { read_sphere_csv(p); }, p, "line 3", "got 9");
    const std::string q = write("n2.csv", hdr + "1,2,3,0.5,0,0,0,0,0,0,0\n");
    expect_input_error([&] { read_sphere_csv(q); }, q, "line 2", "got 11");
  }
  // Non-numeric and non-finite values, with line and column name.
  {
    const std::string p = write("v.csv", hdr + row + "1,2,3,0.5,abc,0,0,0,0,0\n");
    expect_input_error([&] { read_sphere_csv(p); }, p, "line 3, column vx", "not a number");
    const std::string q = write("v2.csv", hdr + "1,2,3,0.5,0,0,0,0,0,1.5x\n");
    expect_input_error([&] { read_sphere_csv(q); }, q, "line 2, column wz", "not a number");
    const std::string e = write("v3.csv", hdr + "1,,3,0.5,0,0,0,0,0,0\n");
    expect_input_error([&] { read_sphere_csv(e); }, e, "line 2, column y", "not a number");
    for (const char* bad : {"inf", "nan", "-inf", "1e999"}) {
      const std::string r = write("f.csv", hdr + "1,2," + bad + ",0.5,0,0,0,0,0,0\n");
      expect_input_error([&] { read_sphere_csv(r); }, r, "line 2, column z", "not finite");
    }
    // an underflow is the nearest double (0 here), not "not finite" (issue 18): accepted as a
    // coordinate, refused as a radius by the radius check
    const std::string u = write("u.csv", hdr + "1,2,1e-400,0.5,0,0,0,0,0,-1e-400\n");
    const LoadedSpheres lu = read_sphere_csv(u);
    ASSERT_EQ(lu.x.size(), 1u);
    EXPECT_EQ(lu.x[0].z(), 0.0);
    EXPECT_EQ(lu.omega[0].z(), 0.0);
    const std::string ur = write("ur.csv", hdr + "1,2,3,1e-400,0,0,0,0,0,0\n");
    expect_input_error([&] { read_sphere_csv(ur); }, ur, "line 2, column radius", "radius > 0");
  }
  // radius <= 0.
  for (const char* bad : {"0", "-1", "-0"}) {
    const std::string p = write("r.csv", hdr + "1,2,3," + std::string(bad) + ",0,0,0,0,0,0\n");
    expect_input_error([&] { read_sphere_csv(p); }, p, "line 2, column radius", "radius > 0");
  }
}

// ---- LAMMPS ------------------------------------------------------------------------------------

TEST_F(SphereFiles, LammpsRoundTripIsBitExact) {
  Spheres s = tricky_spheres();
  // Radii within what LAMMPS itself handles; positions keep the tricky values.
  for (auto& r : s.radius) r = std::min(std::max(r, 1e-3), 10.0) * (1.0 + 1e-16);
  Box box;
  box.length = Vec3(10.0 / 3.0, 0.1, 7.0);
  box.periodic = {true, true, false};
  const double density = 1.0 / 3.0;
  const std::string p = path("s.data");
  write_lammps_data(p, box, s, density);
  const LoadedSpheres l = read_lammps_data(p);
  ASSERT_EQ(l.size(), s.size());
  ASSERT_EQ(l.density.size(), s.size());
  EXPECT_TRUE(l.has_box);
  EXPECT_TRUE(same_bits(l.box_lo, Vec3::Zero()));
  EXPECT_TRUE(same_bits(l.box_hi, box.length));
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(same_bits(l.x[i], s.x[i])) << i;
    EXPECT_TRUE(same_bits(l.v[i], s.v[i])) << i;
    EXPECT_TRUE(same_bits(l.omega[i], s.omega[i])) << i;
    EXPECT_TRUE(same_bits(l.radius[i], s.radius[i])) << i;
    EXPECT_TRUE(same_bits(l.density[i], density)) << i;
  }
  // Empty configuration.
  write_lammps_data(p, box, Spheres{}, density);
  EXPECT_EQ(read_lammps_data(p).size(), 0u);
  EXPECT_THROW(write_lammps_data(p, box, s, 0.0), std::invalid_argument);
}

// What LAMMPS write_data produces for atom_style sphere, shuffled IDs, plus accepted extras.
const char* kLammpsExample =
    "LAMMPS data file via write_data, version 2 Aug 2023, timestep = 0, units = lj\n"
    "\n"
    "3 atoms\n"
    "2 atom types   # trailing comment\n"
    "\n"
    "-1 9 xlo xhi\n"
    "0 10 ylo yhi\n"
    "0.5 10.5 zlo zhi\n"
    "\n"
    "Masses\n"
    "\n"
    "1 1.0\n"
    "2 2.0\n"
    "\n"
    "Atoms # sphere\n"
    "\n"
    "3 1 2.0 1.5 7 8 9 0 0 1\n"
    "1 2 1.0 1.909859317102744 1 2 3 0 0 0\n"
    "2 1 3.0 2.5 4 5 6 -1 0 0\n"
    "\n"
    "Velocities\n"
    "\n"
    "2 0.4 0.5 0.6 0.04 0.05 0.06\n"
    "3 0.7 0.8 0.9 0.07 0.08 0.09\n"
    "1 0.1 0.2 0.3 0.01 0.02 0.03\n";

TEST_F(SphereFiles, LammpsReadsWriteDataOutputInIdOrder) {
  const std::string p = write("ex.data", kLammpsExample);
  const LoadedSpheres l = read_lammps_data(p);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_TRUE(l.has_box);
  EXPECT_EQ(l.box_lo, Vec3(-1, 0, 0.5));
  EXPECT_EQ(l.box_hi, Vec3(9, 10, 10.5));
  EXPECT_EQ(l.x[0], Vec3(1, 2, 3));
  EXPECT_EQ(l.x[1], Vec3(4, 5, 6));
  EXPECT_EQ(l.x[2], Vec3(7, 8, 9));
  EXPECT_EQ(l.radius[0], 0.5);
  EXPECT_EQ(l.radius[1], 1.5);
  EXPECT_EQ(l.radius[2], 1.0);
  EXPECT_EQ(l.density[0], 1.909859317102744);
  EXPECT_EQ(l.density[2], 1.5);
  EXPECT_EQ(l.v[0], Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(l.v[2], Vec3(0.7, 0.8, 0.9));
  EXPECT_EQ(l.omega[1], Vec3(0.04, 0.05, 0.06));
}

TEST_F(SphereFiles, LammpsWithoutVelocitiesAndStyleComment) {
  const std::string p = write("nv.data",
                              "title\n2 atoms\n1 atom types\n0 5 xlo xhi\n0 5 ylo yhi\n"
                              "0 5 zlo zhi\nAtoms\n\n2 1 1 1 3 3 3\n1 1 1 1 1 1 1\n");
  const LoadedSpheres l = read_lammps_data(p);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l.x[0], Vec3(1, 1, 1));
  EXPECT_EQ(l.v[1], Vec3::Zero());
  EXPECT_EQ(l.omega[0], Vec3::Zero());
}

TEST_F(SphereFiles, LammpsErrors) {
  const std::string head =
      "title\n\n2 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n\n";
  // Line numbers below: "Atoms # sphere" is line 9, its data starts at line 11.
  const std::string atoms_kw = "Atoms # sphere\n\n";
  const std::string a1 = "1 1 1.0 1.0 1 1 1\n", a2 = "2 1 1.0 1.0 3 3 3\n";

  const std::string missing = path("nope.data");
  expect_input_error([&] { read_lammps_data(missing); }, missing, "", "cannot open");
  {
    const std::string p = write("empty.data", "");
    expect_input_error([&] { read_lammps_data(p); }, p, "line 1", "empty");
  }
  // Missing Atoms section.
  {
    const std::string p = write("ma.data", head + "Velocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n");
    expect_input_error([&] { read_lammps_data(p); }, p, "Atoms", "missing the Atoms section");
  }
  // Missing header counts.
  {
    const std::string p = write("mh.data", "title\n1 atom types\n" + atoms_kw + a1);
    expect_input_error([&] { read_lammps_data(p); }, p, "header", "'N atoms'");
    const std::string q = write("mt.data", "title\n2 atoms\n" + atoms_kw + a1 + a2);
    expect_input_error([&] { read_lammps_data(q); }, q, "header", "'N atom types'");
  }
  // Count mismatch: fewer lines than declared (at EOF and before the next section), and more.
  {
    const std::string p = write("c1.data", head + atoms_kw + a1);
    expect_input_error([&] { read_lammps_data(p); }, p, "Atoms",
                       "has 1 data line(s) but the header declares 2");
    const std::string q =
        write("c2.data", head + atoms_kw + a1 + "\nVelocities\n\n1 0 0 0 0 0 0\n");
    expect_input_error([&] { read_lammps_data(q); }, q, "Atoms",
                       "has 1 data line(s) but the header declares 2");
    const std::string r = write("c3.data", head + atoms_kw + a1 + a2 + "3 1 1.0 1.0 5 5 5\n");
    expect_input_error([&] { read_lammps_data(r); }, r, "line 13", "more lines than");
    const std::string v =
        write("c4.data", head + atoms_kw + a1 + a2 + "\nVelocities\n\n1 0 0 0 0 0 0\n");
    expect_input_error([&] { read_lammps_data(v); }, v, "Velocities",
                       "has 1 data line(s) but the header declares 2");
  }
  // Bad lines: non-numeric, non-finite, bad ID or type, bad image flag.
  {
    const std::string p = write("b1.data", head + atoms_kw + a1 + "2 1 1.0 1.0 3 abc 3\n");
    expect_input_error([&] { read_lammps_data(p); }, p, "Atoms, line 12", "y 'abc'");
    const std::string q = write("b2.data", head + atoms_kw + a1 + "2 1 1.0 1.0 3 3 nan\n");
    expect_input_error([&] { read_lammps_data(q); }, q, "Atoms, line 12", "finite");
    const std::string r = write("b3.data", head + atoms_kw + "0 1 1.0 1.0 1 1 1\n" + a2);
    expect_input_error([&] { read_lammps_data(r); }, r, "Atoms, line 11", "atom-ID '0'");
    const std::string t = write("b4.data", head + atoms_kw + a1 + "2 2 1.0 1.0 3 3 3\n");
    expect_input_error([&] { read_lammps_data(t); }, t, "Atoms, line 12", "atom-type '2'");
    const std::string u = write("b5.data", head + atoms_kw + a1 + "2 1 1.0 1.0 3 3 3 0 0.5 0\n");
    expect_input_error([&] { read_lammps_data(u); }, u, "Atoms, line 12", "image flag");
    const std::string w = write(
        "b6.data", head + atoms_kw + a1 + a2 + "\nVelocities\n\n1 0 0 0 0 0 0\n2 0 x 0 0 0 0\n");
    expect_input_error([&] { read_lammps_data(w); }, w, "Velocities, line 17", "vy 'x'");
    const std::string d = write("b7.data", head + atoms_kw + a1 + "2 1 1.0 -1.0 3 3 3\n");
    expect_input_error([&] { read_lammps_data(d); }, d, "Atoms, line 12", "density > 0");
  }
  // Duplicated IDs (Atoms and Velocities), and velocities of unknown atoms.
  {
    const std::string p = write("d1.data", head + atoms_kw + a1 + "1 1 1.0 1.0 3 3 3\n");
    expect_input_error([&] { read_lammps_data(p); }, p, "Atoms, line 12",
                       "duplicated (first on line 11)");
    const std::string q = write(
        "d2.data", head + atoms_kw + a1 + a2 + "\nVelocities\n\n2 0 0 0 0 0 0\n2 0 0 0 0 0 0\n");
    expect_input_error([&] { read_lammps_data(q); }, q, "Velocities, line 17", "duplicated");
    const std::string r = write(
        "d3.data", head + atoms_kw + a1 + a2 + "\nVelocities\n\n1 0 0 0 0 0 0\n5 0 0 0 0 0 0\n");
    expect_input_error([&] { read_lammps_data(r); }, r, "Velocities, line 17",
                       "not in the Atoms section");
  }
  // diameter <= 0.
  for (const char* bad : {"0", "-2"}) {
    const std::string p = write("dia.data", head + atoms_kw + a1 + "2 1 " + bad + " 1.0 3 3 3\n");
    expect_input_error([&] { read_lammps_data(p); }, p, "Atoms, line 12", "diameter > 0");
  }
  // Column count other than 7 or 10.
  for (const char* bad :
       {"2 1 1.0 1.0 3 3\n", "2 1 1.0 1.0 3 3 3 0\n", "2 1 1.0 1.0 3 3 3 0 0 0 0\n"}) {
    const std::string p = write("col.data", head + atoms_kw + a1 + bad);
    expect_input_error([&] { read_lammps_data(p); }, p, "Atoms, line 12", "expected 7 columns");
  }
  {
    const std::string p =
        write("vcol.data", head + atoms_kw + a1 + a2 + "\nVelocities\n\n1 0 0 0\n2 0 0 0\n");
    expect_input_error([&] { read_lammps_data(p); }, p, "Velocities, line 16",
                       "expected 7 columns");
  }
  // Triclinic box, unsupported header line, bad box bounds.
  {
    const std::string p =
        write("tri.data",
              "title\n2 atoms\n1 atom types\n0 10 xlo xhi\n0 1 0 xy xz yz\n" + atoms_kw + a1 + a2);
    expect_input_error([&] { read_lammps_data(p); }, p, "header line 5", "triclinic");
    const std::string q =
        write("hdr.data", "title\n2 atoms\n1 atom types\n3 bonds\n" + atoms_kw + a1 + a2);
    expect_input_error([&] { read_lammps_data(q); }, q, "header line 4", "unsupported header line");
    const std::string r =
        write("box.data", "title\n2 atoms\n1 atom types\n5 1 xlo xhi\n" + atoms_kw + a1 + a2);
    expect_input_error([&] { read_lammps_data(r); }, r, "header line 4", "xlo < xhi");
  }
  // Unknown section, other atom style, a second Atoms section.
  {
    const std::string p = write("sec.data", head + atoms_kw + a1 + a2 + "\nBonds\n\n1 1 1 2\n");
    expect_input_error([&] { read_lammps_data(p); }, p, "line 14", "unknown section 'Bonds'");
    const std::string q = write("sty.data", head + "Atoms # atomic\n\n1 1 1 1 1\n2 1 3 3 3\n");
    expect_input_error([&] { read_lammps_data(q); }, q, "Atoms, line 9", "atom style 'atomic'");
    const std::string r = write("two.data", head + atoms_kw + a1 + a2 + "\nAtoms\n\n" + a1 + a2);
    expect_input_error([&] { read_lammps_data(r); }, r, "Atoms, line 14", "second Atoms");
  }
}

TEST_F(SphereFiles, WritersReportUnwritablePath) {
  const std::string p = path("no_such_dir/out.csv");
  expect_input_error([&] { write_sphere_csv(p, tricky_spheres()); }, p, "", "cannot open");
  Box box;
  expect_input_error([&] { write_lammps_data(p, box, tricky_spheres(), 1.0); }, p, "",
                     "cannot open");
}

}  // namespace
}  // namespace sphlub
