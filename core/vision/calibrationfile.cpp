// SPDX-License-Identifier: BSD-3-Clause
#include "calibrationfile.h"

#include "jsonfile.h"

#include "core/format.h"

#include <cmath>

namespace coil::vision {

namespace {

constexpr const char *kSchema = "coilpilot.camera/1";

Result<std::vector<double>> numbers(const json::Value *value, const std::string &field)
{
    if (!value || !value->isArray())
        return Error{format("{}: expected an array of numbers, found {}", field,
                            value ? json::typeName(value->type()) : "nothing")};
    std::vector<double> out;
    for (std::size_t i = 0; i < value->array().size(); ++i) {
        const json::Value &v = value->array()[i];
        if (!v.isNumber())
            return Error{format("{}[{}]: expected a number, found {}", field, i, json::typeName(v.type()))};
        out.push_back(v.number());
    }
    return out;
}

Result<CameraCalibration> fromJson(const json::Value &root)
{
    if (!root.isObject())
        return Error{format("expected an object with schema \"{}\", found {}", kSchema, json::typeName(root.type()))};
    if (Status known = json::rejectUnknownMembers(root, {"schema", "imageSize", "cameraMatrix", "distCoeffs"});
        !known)
        return Error{known.error()};
    for (const char *field : {"schema", "imageSize", "cameraMatrix", "distCoeffs"}) {
        if (!root.find(field))
            return Error{format("{}: missing", field)};
    }
    const json::Value *schema = root.find("schema");
    if (!schema->isString() || schema->string() != kSchema)
        return Error{format("schema: expected \"{}\", found {}", kSchema,
                            schema->isString() ? quote(schema->string()) : json::typeName(schema->type()))};

    CameraCalibration camera;
    const auto size = numbers(root.find("imageSize"), "imageSize");
    if (!size)
        return Error{size.error()};
    if (size.value().size() != 2)
        return Error{format("imageSize: expected [width, height], found {} values", size.value().size())};
    for (int k = 0; k < 2; ++k) {
        const double v = size.value()[k];
        if (v < 1 || v > 100000 || v != std::floor(v))
            return Error{format("imageSize[{}]: expected a whole number of px from 1 to 100000, found {}", k, v)};
    }
    camera.imageSize = cv::Size(static_cast<int>(size.value()[0]), static_cast<int>(size.value()[1]));

    const json::Value *matrix = root.find("cameraMatrix");
    if (!matrix->isArray() || matrix->array().size() != 3)
        return Error{"cameraMatrix: expected 3 rows [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]"};
    for (int r = 0; r < 3; ++r) {
        const auto row = numbers(&matrix->array()[r], format("cameraMatrix[{}]", r));
        if (!row)
            return Error{row.error()};
        if (row.value().size() != 3)
            return Error{format("cameraMatrix[{}]: expected 3 values, found {}", r, row.value().size())};
        for (int c = 0; c < 3; ++c)
            camera.cameraMatrix(r, c) = row.value()[c];
    }
    const cv::Matx33d &k = camera.cameraMatrix;
    if (!(k(0, 0) > 0))
        return Error{format("cameraMatrix[0][0]: fx must be > 0, found {}", k(0, 0))};
    if (!(k(1, 1) > 0))
        return Error{format("cameraMatrix[1][1]: fy must be > 0, found {}", k(1, 1))};
    if (k(0, 1) != 0)
        return Error{format("cameraMatrix[0][1]: the skew must be 0 (OpenCV's model), found {}", k(0, 1))};
    if (k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
        return Error{"cameraMatrix: rows 2 and 3 must be [0, fy, cy] and [0, 0, 1]"};
    if (k(0, 2) < 0 || k(0, 2) > camera.imageSize.width)
        return Error{format("cameraMatrix[0][2]: cx {} px lies outside the image width {}", k(0, 2),
                            camera.imageSize.width)};
    if (k(1, 2) < 0 || k(1, 2) > camera.imageSize.height)
        return Error{format("cameraMatrix[1][2]: cy {} px lies outside the image height {}", k(1, 2),
                            camera.imageSize.height)};

    auto dist = numbers(root.find("distCoeffs"), "distCoeffs");
    if (!dist)
        return Error{dist.error()};
    const std::size_t n = dist.value().size();
    if (n != 4 && n != 5 && n != 8)
        return Error{format("distCoeffs: expected 4, 5 or 8 values (k1 k2 p1 p2 [k3 [k4 k5 k6]]), found {}", n)};
    camera.distCoeffs = std::move(dist).value();
    return camera;
}

} // namespace

Result<CameraCalibration> parseCalibrationJson(std::string_view text)
{
    const auto root = json::parse(text);
    if (!root)
        return Error{root.error()};
    return fromJson(root.value());
}

Result<CameraCalibration> readCalibrationFile(const std::string &path)
{
    const auto root = readJsonFile(path);
    if (!root)
        return Error{root.error()};
    auto camera = fromJson(root.value());
    if (!camera)
        return Error{format("{}: {}", path, camera.error())};
    return camera;
}

} // namespace coil::vision
